"""The FFT plans of an analysis: which transform lengths it runs, whether a warm analysis
builds any plan again, and what a plan costs the first call (issue 16, the first call).

pocketfft (``scipy.fft`` and, separately, ``numpy.fft``) keeps the plans of its last 16
lengths per plan type (complex / real × single / double; ``get_plan`` in
``pocketfft_hdronly.hpp``, shared by the threads): an analysis whose lengths of one type
exceed 16 rebuilds plans on every call, one within it builds each plan once per process. A
fresh child logs every transform of a first and two warm analyses of the 10 s, 50 kHz
benchmark record (the lengths per plan type, each call's thread CPU time and page faults);
a second fresh child then times each (type, length) once with its input and output made
and touched beforehand, three times over: the first transform minus the mean of the next
two is the plan (its twiddles, their first-touch pages) and the transform's own first
buffers.

Run: ``python benchmarks/bench_fft_plans.py`` (``--top N``: the N costliest lengths).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

LOG = r"""
import json, resource, sys, threading, time
import numpy.fft._pocketfft as npp
import scipy.fft._pocketfft.basic as basic
LOG, CUR = [], {"call": None}
class Spy:
    def __init__(self, inner, lib): self._inner, self._lib = inner, lib
    def __getattr__(self, name):
        f = getattr(self._inner, name)
        if name.startswith("_") or not callable(f): return f
        def wrap(*a, **k):
            x = a[0]
            if self._lib == "scipy":
                n = a[2] if name == "c2r" else x.shape[a[1][0]]
                kind = {"c2c": "complex", "r2c": "real", "c2r": "real"}.get(name, name)
            else:
                n, kind = x.shape[-1], "complex" if "rfft" not in name else "real"
            prec = "single" if str(x.dtype) in ("float32", "complex64") else "double"
            t0 = time.thread_time(); f0 = resource.getrusage(resource.RUSAGE_THREAD).ru_minflt
            out = f(*a, **k)
            t1 = time.thread_time(); f1 = resource.getrusage(resource.RUSAGE_THREAD).ru_minflt
            LOG.append({"call": CUR["call"], "lib": self._lib, "fn": name, "kind": kind,
                        "prec": prec, "n": int(n), "shape": list(x.shape), "dtype": str(x.dtype),
                        "thread": threading.current_thread().name, "cpu_ms": 1e3 * (t1 - t0),
                        "faults": f1 - f0})
            return out
        return wrap
basic.pfft = Spy(basic.pfft, "scipy")
npp.pfu = Spy(npp.pfu, "numpy")
from bearingdiag.diagnose.pipeline import analyze
from bearingdiag.io import read
rec = read(sys.argv[1])
for c in ("first", "warm1", "warm2"):
    CUR["call"] = c
    analyze(rec, "skf-6205", rpm=1797.0)
json.dump(LOG, open(sys.argv[2], "w"))
"""

COST = r"""
import json, resource, sys, time
import numpy as np
from scipy.fft._pocketfft import pypocketfft as pfft
keys = json.load(open(sys.argv[1]))
def prep(lib, fn, dtype, n, rows):
    shape = (rows, n) if rows else (n,)
    ax = (len(shape) - 1,)
    real = np.float32 if dtype in ("complex64", "float32") else np.float64
    cplx = np.complex64 if real is np.float32 else np.complex128
    if fn == "c2r":
        x, out = np.ones(shape[:-1] + (n // 2 + 1,), cplx), np.ones(shape, real)
        return lambda: pfft.c2r(x, ax, n, False, 0, out, 1)
    if fn == "r2c":
        x, out = np.ones(shape, real), np.ones(shape[:-1] + (n // 2 + 1,), cplx)
        return lambda: pfft.r2c(x, ax, True, 0, out, 1)
    x, out = np.ones(shape, cplx), np.ones(shape, cplx)
    if lib == "numpy":
        return lambda: np.fft.ifft(x, axis=-1, out=out)
    return lambda: pfft.c2c(x, ax, fn == "c2c", 0, out, 1)
res = []
for k in keys:
    f = prep(*k)
    t = []
    for _ in range(3):
        c0 = time.thread_time(); f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        f()
        t.append((1e3 * (time.thread_time() - c0),
                  resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0))
    res.append([k, t[0][0] - (t[1][0] + t[2][0]) / 2, t[0][1] - (t[1][1] + t[2][1]) / 2,
                (t[1][0] + t[2][0]) / 2])
print(json.dumps(res))
"""


def main() -> None:
    top = int(sys.argv[sys.argv.index("--top") + 1]) if "--top" in sys.argv else 15
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bench_startup import MAKE

    with tempfile.TemporaryDirectory() as d:
        wav, log = Path(d) / "rec.wav", Path(d) / "log.json"
        subprocess.run([sys.executable, "-c", MAKE, str(wav), str(ROOT / "tests")], check=True)
        subprocess.run([sys.executable, "-c", LOG, str(wav), str(log)], check=True, cwd=d)
        calls = json.loads(log.read_text())
        keys, seen = [], set()
        for c in calls:
            k = (c["lib"], c["fn"], c["dtype"], c["n"], c["shape"][0] if len(c["shape"]) > 1 else 0)
            if c["call"] == "first" and k[:4] not in seen:
                seen.add(k[:4])
                keys.append(k)
        kp = Path(d) / "keys.json"
        kp.write_text(json.dumps(keys))
        out = subprocess.run([sys.executable, "-c", COST, str(kp)], check=True, cwd=d,
                             capture_output=True, text=True)  # fmt: skip
        cost = json.loads(out.stdout.strip().splitlines()[-1])
    print("transform lengths per plan type (pocketfft keeps 16 per type and library):")
    for call in ("first", "warm1", "warm2"):
        types: dict[tuple, set] = defaultdict(set)
        for c in calls:
            if c["call"] == call:
                types[(c["lib"], c["kind"], c["prec"])].add(c["n"])
        cs = [c for c in calls if c["call"] == call]
        print(
            f"  {call:5s}: {len(cs)} transforms, {sum(len(v) for v in types.values())} "
            f"(type, length) plans, CPU in them {sum(c['cpu_ms'] for c in cs):.1f} ms, "
            f"faults {sum(c['faults'] for c in cs)}; per type "
            + ", ".join(f"{'/'.join(k)} {len(v)}" for k, v in sorted(types.items()))
        )
    first = {(c["lib"], c["kind"], c["prec"], c["n"]) for c in calls if c["call"] == "first"}
    warm = {(c["lib"], c["kind"], c["prec"], c["n"]) for c in calls if c["call"] == "warm2"}
    worst = max(
        len({k[3] for k in first if k[:3] == t}) for t in {k[:3] for k in first}
    )  # fmt: skip
    print(
        f"  most lengths of one plan type: {worst} (≤ 16: no warm analysis rebuilds a plan); "
        f"lengths of the first call only: {sorted(k[3] for k in first - warm)}"
    )
    cost.sort(key=lambda r: -r[1])
    print(f"one-time cost per (library, transform, dtype, length), the {top} costliest:")
    for k, ms, flt, comp in cost[:top]:
        print(f"  {ms:6.2f} ms CPU, {flt:6.0f} faults (a transform {comp:5.2f} ms)  {k[:4]}")
    print(
        f"all {len(cost)}: {sum(r[1] for r in cost):.1f} ms CPU, {sum(r[2] for r in cost):.0f} "
        "faults (one fresh process; median several runs on a loaded machine)"
    )


if __name__ == "__main__":
    main()
