"""Long recordings in bounded memory, every format (issue 16, part 2).

Writes a float32 WAV at 50 kHz tiled from a 10 s simulated excerpt (an inner-race fault at
-10 dB SNR, ``tests/synth.py``) into a temporary folder, runs the whole CLI
``bearingdiag analyze --json`` on the excerpt and on the long file, and prints wall time, CPU time
and peak RSS (GNU time's figures for the child alone) of each, and whether the verdicts agree.
The files are deleted afterwards.

Targets for 1 h (the default): peak RSS ≤ 400 MB, wall ≤ 90 s on 2 cores, the excerpt's verdict.

``--csv M``, ``--mat M``, ``--mat73 M``, ``--tdms M`` also write the same tiled signal for M
minutes as a one-column CSV (``# fs_hz`` / ``# unit`` comments, 9 significant digits), an
uncompressed MAT v5 file (``save -v6`` layout), a MAT v7.3 (HDF5, chunked) file and a TDMS file
(one segment per excerpt), and the same 10 s excerpt in that format (the baseline, run in the
same process). For each the ratio of the long file's peak RSS to its excerpt's is printed, with
the growth in bytes per sample beyond the excerpt (0 when the peak does not grow with the
length: the issue-16 target for every format) and whether the verdicts agree.

Run: ``nice -n 10 python benchmarks/bench_long.py [MINUTES] [--csv M] [--mat M] [--mat73 M]
[--tdms M]`` (MINUTES of WAV, default 60; 0 skips the WAV).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FS = 50_000

EXCERPT = """\
import sys
sys.path.insert(0, sys.argv[2])
from synth import impulse_train
from bearingdiag.bearing.geometry import load_bearing
from bearingdiag.bearing.kinematics import characteristic_frequencies
from bearingdiag.io import write_wav
f = characteristic_frequencies(load_bearing("skf-6205"), 1797)
x = impulse_train(f.bpfi_hz, 50000.0, 10.0, f_mod=f.shaft_hz, snr_db=-10, seed=1)
write_wav(sys.argv[1], x, 50000.0, unit="m/s^2")
"""

#: Writes ``argv[2]`` in format ``argv[3]`` with ``argv[4]`` minutes tiled from the excerpt
#: WAV ``argv[1]`` (float32 values), one excerpt at a time (the writer's memory is bounded too).
TILE = """\
import struct, sys
import numpy as np
import soundfile as sf
x, fs = sf.read(sys.argv[1], dtype="float32")
out, fmt, n_total = sys.argv[2], sys.argv[3], int(round(float(sys.argv[4]) * 60 * fs))
tiles = [(i, min(x.size, n_total - i)) for i in range(0, n_total, x.size)]
if fmt == "wav":
    from bearingdiag.io.write import _no_peak_chunk
    with sf.SoundFile(out, "w", samplerate=int(fs), channels=1, subtype="FLOAT") as f:
        _no_peak_chunk(sf, f)
        f.comment = "bearingdiag unit=m/s^2"
        for _, k in tiles:
            f.write(x[:k])
elif fmt == "csv":
    def lines(v):
        return "\\n".join(f"{u:.9g}" for u in v.tolist()) + "\\n"
    text = lines(x)
    with open(out, "w", encoding="ascii") as fh:
        fh.write(f"# fs_hz: {fs:g}\\n# unit: m/s^2\\n")
        for _, k in tiles:
            fh.write(text if k == x.size else lines(x[:k]))
elif fmt == "mat":  # MAT v5, uncompressed: header, scalar fs, then acc (n x 1 double)
    def element(name, n):
        nm = name.encode() + b"\\0" * (-len(name) % 8)
        body = (struct.pack("<II", 6, 8) + struct.pack("<II", 6, 0)
                + struct.pack("<IIii", 5, 8, n, 1) + struct.pack("<II", 1, len(name)) + nm
                + struct.pack("<II", 9, 8 * n))
        return struct.pack("<II", 14, len(body) + 8 * n) + body
    with open(out, "wb") as fh:
        fh.write(b"MATLAB 5.0 MAT-file, written by bench_long.py".ljust(116, b" ")
                 + b"\\0" * 8 + struct.pack("<H", 0x0100) + b"IM")
        fh.write(element("fs", 1) + struct.pack("<d", fs))
        fh.write(element("acc", n_total))
        for _, k in tiles:
            fh.write(x[:k].astype("<f8").tobytes())
elif fmt == "mat73":
    import h5py
    with h5py.File(out, "w", userblock_size=512) as f:
        d = f.create_dataset("acc", shape=(1, n_total), dtype="f8", chunks=(1, 1 << 16))
        d.attrs["MATLAB_class"] = np.bytes_("double")
        for i, k in tiles:
            d[0, i : i + k] = x[:k]
        f["fs"] = np.array([[fs]])
        f["fs"].attrs["MATLAB_class"] = np.bytes_("double")
    with open(out, "r+b") as fh:
        fh.write(b"MATLAB 7.3 MAT-file, written by bench_long.py".ljust(116, b" ")
                 + b"\\0" * 8 + struct.pack("<H", 0x0200) + b"IM")
elif fmt == "tdms":
    from nptdms import ChannelObject, TdmsWriter
    props = {"wf_increment": 1.0 / fs, "unit_string": "m/s^2"}
    with TdmsWriter(out) as w:
        for _, k in tiles:
            part = x[:k].astype(np.float64)
            w.write_segment([ChannelObject("vib", "acc", part, properties=props)])
if fmt in ("mat", "mat73"):
    with open(out.rsplit(".", 1)[0] + ".yaml", "w") as fh:
        fh.write("unit: m/s^2\\n")
"""

SUFFIX = {"wav": ".wav", "csv": ".csv", "mat": ".mat", "mat73": ".mat", "tdms": ".tdms"}


def _run(cmd: list[str], gnu_time: str | None) -> tuple[float, float, float, dict]:
    full = [gnu_time, "-f", "%U %S %M", *cmd] if gnu_time else cmd
    t0 = time.perf_counter()
    r = subprocess.run(full, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()[-400:]}")
    cpu = rss = float("nan")
    if gnu_time:
        user, system, kb = r.stderr.strip().splitlines()[-1].split()
        cpu, rss = float(user) + float(system), int(kb) / 1024
    return wall, cpu, rss, json.loads(r.stdout)


#: Opens a long file block-wise and closes it: a CSV's whole parse (into its temporary float64
#: copy), without the analysis, so the CSV row can say where its time goes.
OPEN_ONLY = """\
import json, sys, time
import pandas  # imported before the clock starts: the parse alone is timed
from bearingdiag.diagnose.config import default_config
from bearingdiag.diagnose.streaming import open_long
stream = default_config().stream
c0, t0 = time.process_time(), time.perf_counter()
src = open_long(sys.argv[1], stream=stream)
c1, t1 = time.process_time(), time.perf_counter()
assert src is not None, "not streamed"
src.close()
print(json.dumps({"wall_s": t1 - t0, "cpu_s": c1 - c0}))
"""


def _cli(p: Path) -> list[str]:
    return [sys.executable, "-m", "bearingdiag", "analyze", str(p), "-b", "skf-6205",
            "--rpm", "1797", "--json"]  # fmt: skip


def _write(excerpt: Path, out: Path, fmt: str, minutes: float) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", TILE, str(excerpt), str(out), fmt, str(minutes)],
                   check=True)  # fmt: skip
    return time.perf_counter() - t0


def _parse(argv: list[str]) -> tuple[float, dict[str, float]]:
    args, others = list(argv), {}
    for fmt in ("csv", "mat", "mat73", "tdms"):
        if f"--{fmt}" in args:
            i = args.index(f"--{fmt}")
            others[fmt] = float(args[i + 1])
            del args[i : i + 2]
    return (float(args[0]) if args else 60.0), others


def main() -> None:
    minutes, others = _parse(sys.argv[1:])
    gnu_time = shutil.which("time") or ("/usr/bin/time" if Path("/usr/bin/time").exists() else None)
    rows = []
    with tempfile.TemporaryDirectory() as d:
        wav = Path(d) / "excerpt.wav"
        subprocess.run([sys.executable, "-c", EXCERPT, str(wav), str(ROOT / "tests")], check=True)
        ws, cs, rs, js = _run(_cli(wav), gnu_time)
        print("                               wall       CPU      peak RSS   verdict")
        print(f"10 s excerpt (WAV)       {ws:8.2f} s {cs:8.2f} s {rs:8.1f} MB   "
              f"{js['diagnosis']['fault']}")  # fmt: skip
        if minutes > 0:
            long_ = Path(d) / "long.wav"
            t_write = _write(wav, long_, "wav", minutes)
            wl, cl, rl, jl = _run(_cli(long_), gnu_time)
            long_.unlink()
            blocks = len(jl["indicators"].get("blocks", []))
            same = jl["diagnosis"]["fault"] == js["diagnosis"]["fault"]
            print(f"{minutes:g} min WAV ({minutes * 60 * FS * 4 / 1e6:.0f} MB, written in "
                  f"{t_write:.0f} s): {wl:8.2f} s {cl:8.2f} s {rl:8.1f} MB   "
                  f"{jl['diagnosis']['fault']}  ({blocks} blocks, "
                  f"{minutes * 60 / wl:.0f}x real time)")  # fmt: skip
            print(f"  peak RSS ≤ 400 MB: {'yes' if rl <= 400 else 'no'}; wall ≤ 90 s (1 h, pro "
                  f"rata): {'yes' if wl <= 90 * minutes / 60 else 'no'}; same verdict: "
                  f"{'yes' if same else 'no'}")  # fmt: skip
        for fmt, m in others.items():
            ex = Path(d) / f"excerpt_{fmt}{SUFFIX[fmt]}"
            lo = Path(d) / f"long_{fmt}{SUFFIX[fmt]}"
            _write(wav, ex, fmt, 10 / 60)
            t_write = _write(wav, lo, fmt, m)
            mb = lo.stat().st_size / 1e6
            we, _ce, re_, je = _run(_cli(ex), gnu_time)
            wl, cl, rl, jl = _run(_cli(lo), gnu_time)
            op = _run([sys.executable, "-c", OPEN_ONLY, str(lo)], gnu_time)[3]
            wo, co = op["wall_s"], op["cpu_s"]
            lo.unlink()
            grow = max(rl - re_, 0.0) * 2**20 / (m * 60 * FS - 10 * FS)
            same = jl["diagnosis"]["fault"] == je["diagnosis"]["fault"] == js["diagnosis"]["fault"]
            rows.append((fmt, m, mb, t_write, we, re_, wl, cl, rl, jl, grow, same, wo, co))
    for fmt, m, mb, t_write, we, re_, wl, cl, rl, jl, grow, same, wo, co in rows:
        print(f"{fmt:5s} 10 s excerpt       {we:8.2f} s            {re_:8.1f} MB   (baseline)")
        print(f"{fmt:5s} {m:g} min ({mb:.0f} MB, written in {t_write:.0f} s) {wl:8.2f} s "
              f"{cl:8.2f} s {rl:8.1f} MB   {jl['diagnosis']['fault']}")  # fmt: skip
        print(f"  RATIO peak {m:g} min / 10 s excerpt: {rl / re_:.2f}x; growth "
              f"{grow:.1f} bytes per sample beyond the excerpt (bounded: 0; read whole was ~85); "
              f"same verdict: {'yes' if same else 'no'}; {m * 60 / wl:.0f}x real time")  # fmt: skip
        print(f"  of which opening it (for CSV: the whole parse into the temporary copy, one "
              f"core; timed in a child after its imports): wall {wo:.2f} s, CPU {co:.2f} s = "
              f"{co / cl:.0%} of the run's CPU; for 1 h pro rata {co * 60 / m:.0f} s CPU "
              f"({co / (m * 60) * 1e9 / FS:.0f} ns per sample)")  # fmt: skip


if __name__ == "__main__":
    main()
