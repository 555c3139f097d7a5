"""The `simulate` command: the 5-DOF nonlinear bearing model → WAV/CSV signal + truth sidecar."""

from __future__ import annotations

from pathlib import Path

import typer

from bearingdiag.cli._common import command


# one simulation allocates a bounded set of objects: the collector paused for the process's
# own run stays paused (it would only traverse what numba's import and cache load leave)
@command(collector="paused")
def simulate(
    bearing: str = typer.Option(
        "skf-6205", "--bearing", "-b", help="Catalog name or path to a bearing YAML."
    ),
    rpm: float = typer.Option(1797.0, "--rpm", help="Shaft speed (rpm)."),
    fault: str = typer.Option("none", "--fault", help="none | outer | inner | ball."),
    defect_width: float | None = typer.Option(
        None,
        "--defect-width",
        help="Defect width along the rolling direction (mm); default 0.1778 (CWRU 0.007 in).",
    ),
    defect_depth: float | None = typer.Option(
        None, "--defect-depth", help="Defect depth (mm), caps the ball drop; default 0.2794."
    ),
    defect_angle: float = typer.Option(
        0.0, "--defect-angle", help="Defect position, degrees from the load line."
    ),
    profile: str = typer.Option(
        "ballpath", "--profile", help="Defect entry/exit profile: ballpath | halfsine | rect."
    ),
    clearance: float | None = typer.Option(
        None, "--clearance", help="Diametral clearance P_d (µm); default from the preset (20)."
    ),
    radial_load: float | None = typer.Option(
        None,
        "--radial-load",
        "--load",
        help="External radial load F_r on the shaft (N), default from the preset (1000); the "
        "bearing carries F_r + the shaft weight, written to the sidecar as radial_load_n.",
    ),
    duration: float | None = typer.Option(
        None,
        "--duration",
        help="Record length (s); default: long enough for analyze to test the cage family "
        "(20 cage periods + 5 %, rounded up to 0.5 s, at least 2 s).",
    ),
    fs: float = typer.Option(50000.0, "--fs", help="Output sampling rate (Hz)."),
    snr: float | None = typer.Option(
        None, "--snr", help="Noise as a target SNR (dB) instead of the sensor floor."
    ),
    noise: float | None = typer.Option(
        None, "--noise", help="Noise RMS in the output unit; default 0.01 m/s² (≈1 mg), 0 = none."
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the slip schedule and the noise."),
    preset: str = typer.Option("cwru6205", "--preset", help="cwru6205 | sawalhi | paper."),
    unit: str = typer.Option("m/s^2", "--unit", help="Output unit: m/s^2 | g."),
    step_us: float | None = typer.Option(
        None, "--step-us", help="RK4 step (µs); default 5, refused above the stability limit."
    ),
    reference: bool = typer.Option(False, "--reference", help="Use the 1 µs reference step."),
    slip: str | None = typer.Option(
        None, "--slip", help="Slip model: jitter | walk | none; default from the preset (jitter)."
    ),
    rpm_profile: str | None = typer.Option(
        None,
        "--rpm-profile",
        help="Varying speed instead of --rpm: START:END (linear, rpm, e.g. 600:2400), "
        "sine:MEAN:AMPLITUDE:PERIOD_S, or a CSV of time_s,rpm.",
    ),
    out: Path = typer.Option(..., "--out", "-o", help="Output FILE.wav (float32) or FILE.csv."),
) -> None:
    """Simulate a bearing and write the resonator acceleration plus a truth sidecar."""
    from bearingdiag.errors import ParameterError
    from bearingdiag.sim._write import write_simulation
    from bearingdiag.sim.run import simulate as run_simulation

    if out.suffix.lower() not in (".wav", ".csv"):
        raise ParameterError(f"{out}: --out must end in .wav or .csv")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():  # refused before the simulation, not after it
        raise ParameterError(f"{out}: cannot write (folder {parent} does not exist)")
    if out.is_dir():
        raise ParameterError(f"{out}: is a folder, not a file")
    if duration is None:
        duration = _default_duration_s(bearing, rpm)
    curve = None
    if rpm_profile is not None:
        from bearingdiag.io.rpm_profile import speed_profile_from_option

        curve = speed_profile_from_option(rpm_profile, duration)
    res = run_simulation(
        bearing,
        rpm,
        fault,
        defect_width_mm=defect_width,
        defect_depth_mm=defect_depth,
        defect_angle_deg=defect_angle,
        profile=profile,
        clearance_um=clearance,
        radial_load_n=radial_load,
        duration_s=duration,
        fs=fs,
        snr_db=snr,
        noise_rms=noise,
        seed=seed,
        preset=preset,
        unit=unit,
        step_us=step_us,
        reference=reference,
        slip=slip,
        rpm_profile=curve,
    )
    sig, side = write_simulation(res, out, bearing)
    t = res.truth
    for w in res.warnings:
        typer.echo(f"warning: {w}", err=True)
    typer.echo(
        f"wrote {sig} ({res.x.size} samples, {res.fs:g} Hz, {res.unit}) and {side}; "
        + (
            f"speed {t['rpm_profile']['min_rpm']:.0f}–{t['rpm_profile']['max_rpm']:.0f} rpm; "
            if "rpm_profile" in t
            else ""
        )
        + f"fault={t['fault']} bearing load {t['static']['bearing_load_n']:.0f} N, "
        f"BPFO {t['expected_hz']['bpfo']:.2f} Hz, BPFI {t['expected_hz']['bpfi']:.2f} Hz"
    )


def _default_duration_s(bearing: str, rpm: float) -> float:
    """Enough cage periods for ``analyze`` to test every family (its default min_periods), so
    the default record never triggers the analysis' own "shorter than 20 cage periods"
    warning. The count comes from :mod:`bearingdiag.constants`: importing the analysis for it
    cost a plain ``simulate`` ~0.3 s (issue 16)."""
    import math

    from bearingdiag.bearing.geometry import load_bearing
    from bearingdiag.bearing.kinematics import characteristic_frequencies
    from bearingdiag.constants import MIN_CAGE_PERIODS
    from bearingdiag.diagnose.context import check_rpm

    ftf_hz = float(characteristic_frequencies(load_bearing(bearing), check_rpm(rpm)).ftf_hz)
    return max(2.0, math.ceil(1.05 * MIN_CAGE_PERIODS / ftf_hz * 2.0) / 2.0)
