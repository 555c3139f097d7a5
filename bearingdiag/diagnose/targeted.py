"""A targeted demodulation band: the cell of the kurtogram's tree where a fault family's own
series is strongest (issue 14.2).

Every other candidate band is chosen for its impulsiveness (the kurtogram's cells, Antoni
2007) or is a fixed whitened band. Non-periodic transients — Poisson impacts, a knock, a
loose part — are impulsive too and capture every kurtosis-chosen cell while the fault's
series sits in another cell of the same tree (Antoni & Randall 2006, MSSP 20:308 §5;
Barszcz & Jabłoński 2011, MSSP 25:431). The *targeted* selectors of Smith, Borghesani, Ni,
Wang & Peng (2019, MSSP 134:106302; e.g. the IESFOgram of Mauricio et al. 2020) rate each
cell by the envelope-spectrum evidence of the fault frequencies themselves. Here each cell is
rated by each family's joint statistic (harmonics and sidebands normalised by their local
floor, the slip common to every line: :mod:`~bearingdiag.diagnose.joint`), read in the cell's
squared envelope spectrum, and the best cell over cells × families is the band.

The selection is a maximum over M cells, so the band carries ``multiplicity`` = M and every
family's p-value in it is multiplied by M (Bonferroni over the cells,
:func:`with_multiplicity`) — by 2M for a family read through the transient gate where the
gate changed a cell (its p-value is then one of M cells × two readings: :func:`searched`):
the family-wise false-alarm rate the user sets holds whatever the rating chose. Every later
rule (impulsiveness, random-part re-test, explanation between families, shaft synchronism)
applies to the band as to any other.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any, NamedTuple

import numpy as np

from bearingdiag.diagnose.joint_null import significance_db

#: a cell must span at least this many times the highest cyclic frequency examined: the
#: squared envelope of a band B wide carries cyclic frequencies up to B only, from the B − α
#: bin pairs α apart, so at 2·α_max every line examined is the beat of at least half its bins
MIN_WIDTH_FACTOR = 2.0


class CellPick(NamedTuple):
    """The targeted band's cell as :func:`select_cell` chose it.

    Attributes
    ----------
    band_hz : (float, float)
        The cell's edges (clipped at the floor).
    cells : int
        M, the number of cells the maximum was taken over.
    family : str
        The family whose rating chose it ("" when no family has a line in any cell).
    log10_p : float
        Its rating there (0.0 when nothing is confirmed or present).
    readings : int
        The readings the cells were rated on: 2 where the gate changed a cell, else 1.
    gated : bool
        The band's SES is to be taken through the gate: the gate is on and the family that
        chose the cell is read through it (not in :func:`read_ungated`).
    """

    band_hz: tuple[float, float]
    cells: int
    family: str
    log10_p: float
    readings: int
    gated: bool


class _Rated(NamedTuple):
    """A family's rating in one cell of the tree (:func:`_pick`)."""

    log10_p: float
    cell: int
    family: str


def mimicked_families(shaft_force: bool) -> tuple[str, ...]:
    """The race families a healthy bearing's own deterministic vibration mimics: its varying
    compliance repeats at BPFO under any fixed load, and under a load that turns with the shaft
    (``shaft_force``, :func:`~bearingdiag.diagnose.families.rotating_load`) at BPFI with ±f_s
    sidebands (methods.md §4 item 4). The one decision of which families the tests against that
    vibration gate (random part, carrier veto) and which are read without the transient gate
    (:func:`read_ungated`)."""
    return ("outer", "inner") if shaft_force else ("outer",)


def read_ungated(
    specs: list[Any], shaft_force: bool, resolution_hz: float, cfg: Any
) -> tuple[str, ...]:
    """The families rated and read in the targeted band as the record is, not through the
    transient gate (:func:`~bearingdiag.dsp.transients.gate_transients`; methods.md §4
    item 6): those of :func:`mimicked_families`, and every family whose predicted frequency
    lies within the slip window of one of theirs (:func:`~bearingdiag.diagnose.verdict.
    within_slip`: the two read the same lines).

    The gate takes out what hid a fault's series, and a healthy loaded bearing's varying
    compliance with it: behind Poisson impacts its BPFO comb is as hidden as a spall's, and the
    tests that refuse it (the carrier veto, the load-zone rule) have nothing to test in a band
    near fs/2 — on the independent model's healthy loaded bearings with impacts the gated
    reading alarmed where the record's did not (review26 finding 5). So the outer race (and
    the inner race under a rotating load) is read as the record is and tested on that
    reading: a cell the gated rating chooses for it gives way to the record's own rating
    (:func:`select_cell`), and in a gated cell it is read on the cell's ungated SES
    (:func:`~bearingdiag.diagnose.band_chain.band_evidence`). A family whose series is
    indistinguishable from theirs goes with them: read through the gate, it would take the
    same lines on a cleaner reading and win against them (review27 finding 6: a paper-train
    unit's outer spall, BDF 0.9 % from BPFO, became "ball"), or take a VC comb no VC test
    looks at. The others — the ball (no healthy mechanism repeats at 2·BSF) and the inner
    race without a rotating load — are read through the gate."""
    from bearingdiag.diagnose.verdict import within_slip

    mim = mimicked_families(shaft_force)
    ref = [float(s.f_hz) for s in specs if s.fault in mim]
    return tuple(
        s.fault
        for s in specs
        if s.fault in mim or any(within_slip(float(s.f_hz), r, resolution_hz, cfg) for r in ref)
    )


def targeted_cell(
    spec: np.ndarray,
    n: int,
    fs: float,
    families: list[Any],
    f_lo: float,
    alpha_max_hz: float,
    shaft_hz: float,
    cfg: Any,
    gate: bool = False,
) -> tuple[tuple[float, float], int, Any, int] | None:
    """The targeted band's cell (above the floor ``f_lo``), the number of cells M it was
    chosen among, its SES over the whole record (:func:`select_cell`; Smith et al. 2019's
    targeted selectors) and the number of readings (1, or 2 where the gate changed a cell:
    :func:`searched`), or None when no cell is eligible. With ``gate``, a cell chosen for a
    family not in :func:`read_ungated` has its SES taken with isolated transients gated out
    (``SES.gated_windows`` says whether the gate took any)."""
    from bearingdiag.dsp.envelope import ses_from_rfft

    pick = select_cell(
        spec, n, fs, families, f_lo_hz=f_lo, alpha_max_hz=alpha_max_hz, shaft_hz=shaft_hz,
        shaft_unc_hz=0.003 * shaft_hz, cfg=cfg, gate=gate,
    )  # fmt: skip
    if pick is None:
        return None
    ses = ses_from_rfft(spec, n, fs, pick.band_hz, alpha_max_hz=alpha_max_hz, gate=pick.gated)
    # the band's own gate acting where the rating's did not is a second reading as well
    return pick.band_hz, pick.cells, ses, 2 if ses.gated_windows else pick.readings


def _tree_ses(
    spec: np.ndarray,
    n: int,
    fs: float,
    f_lo_hz: float,
    n_alpha: int,
    min_width_hz: float,
    gate: bool = False,
) -> tuple[list[tuple[float, float]], np.ndarray]:
    """The eligible cells of the fast kurtogram's tree at least ``min_width_hz`` wide and
    their |SES| up to bin ``n_alpha``, as ``(edges in Hz, amplitudes (R × cells × n_alpha))``:
    R = 1, the record's reading; with ``gate`` R = 2 where the gate changed a cell, the
    record's and the reading with isolated transients gated out (:func:`_cell_ses`).

    The tree's binary (2^k cells) and ternary (3·2^(k−1) cells) levels, k ≥ 1 (Antoni 2007).
    A cell is eligible when at least half of it lies above ``f_lo_hz``; its band is clipped
    there. Only the finest binary and the finest ternary level are demodulated (batched FFT
    band method in single precision, the part below ``f_lo_hz`` zeroed); a coarser cell's
    complex SES is the sum of its two children's. That sum leaves out the beats between bins
    on either side of the children's common edge, at most α/(2W − α) of a cell's bin pairs at
    cyclic frequency α (a third at α_max for the finest parents, less above): a rating, at
    the cost of two passes over the spectrum instead of one per level."""
    edges: list[tuple[float, float]] = []
    levels: list[np.ndarray] = []
    half = fs / 2
    for base in (1, 3):  # binary, ternary
        k = 1
        while half / (base * 2 ** (k if base == 1 else k - 1)) >= 2 * min_width_hz:
            k += 1
        nb = base * 2 ** (k if base == 1 else k - 1)
        if half / nb < min_width_hz:
            continue
        c = _cell_ses(spec, n, fs, f_lo_hz, nb, n_alpha, gate)
        while nb >= (2 if base == 1 else 3):
            bw = half / nb
            rows = [
                i for i in range(nb) if min((i + 1) * bw, half) - max(i * bw, f_lo_hz) >= 0.5 * bw
            ]
            edges += [(max(i * bw, f_lo_hz), min((i + 1) * bw, half)) for i in rows]
            if rows:  # the level's |SES| in one pass (the same values row by row)
                levels.append(np.abs(c[:, rows]))
            if nb % 2:
                break
            c = c[:, 0::2] + c[:, 1::2]
            nb //= 2
    if not levels:
        return [], np.zeros((1, 0, n_alpha))
    r = max(a.shape[0] for a in levels)  # a level the gate left as it is: its one reading twice
    return edges, np.concatenate([np.broadcast_to(a, (r, *a.shape[1:])) for a in levels], axis=1)


def _cell_ses(
    spec: np.ndarray, n: int, fs: float, f_lo_hz: float, nb: int, n_alpha: int, gate: bool = False
) -> np.ndarray:
    """Complex SES, bins 0…``n_alpha`` − 1, of each of the ``nb`` equal cells of [0, fs/2]
    (the part below ``f_lo_hz`` zeroed; cells wholly below it are zero): the FFT band method,
    batched, in single precision (a rating only), shape (R, nb, n_alpha). R = 1; with
    ``gate`` R = 2 where the gate changed a cell: the second reading with isolated transients
    gated out as in the band's own SES (a cell the gate leaves as it is shares the first
    reading's row; where it changed none, the one reading is both)."""
    import scipy.fft as sfft

    from bearingdiag.dsp._fft import fast_len
    from bearingdiag.dsp.transients import GATE_WINDOW_CYCLES, gated_rows

    df = fs / n
    n_half = spec.size - 1
    i_lo = math.ceil(f_lo_hz / df - 1e-9)
    bounds = [round(i * n_half / nb) for i in range(nb + 1)]
    width = max(bounds[i + 1] - bounds[i] for i in range(nb))
    # |z|² of a band of `width` bins has lags below `width`: m ≥ width + n_alpha keeps every
    # lag up to n_alpha free of aliases (any such m: the same bins to rounding; the fastest
    # length in single precision, dsp/_fft.py)
    m = fast_len(width + n_alpha + 1, np.complex64)
    live = [i for i in range(nb) if bounds[i + 1] > i_lo]
    z = np.zeros((len(live), m), dtype=np.complex64)
    for r, i in enumerate(live):
        i0, i1 = max(bounds[i], i_lo), bounds[i + 1]
        z[r, i0 - bounds[i] : i1 - bounds[i]] = spec[i0:i1]
    z = sfft.ifft(z, axis=-1, overwrite_x=True)
    e = z.real**2
    e += z.imag**2
    del z
    moved = np.zeros(0, dtype=np.intp)
    if gate:  # isolated transients gated out as in the band's own SES (windows of 4/α_max:
        # n_alpha ≈ α_max·T bins over m samples per T); only the rows it changed are redone
        w = round(GATE_WINDOW_CYCLES * m / n_alpha)
        moved, eg = gated_rows(e, w)  # the changed rows gated, a copy
        eg -= eg.mean(axis=-1, keepdims=True)
    out = np.zeros((2 if moved.size else 1, nb, n_alpha), dtype=np.complex64)
    e -= e.mean(axis=-1, keepdims=True)
    out[0, live] = sfft.rfft(e, axis=-1)[:, :n_alpha]
    if moved.size:
        out[1] = out[0]
        out[1, np.asarray(live)[moved]] = sfft.rfft(eg, axis=-1)[:, :n_alpha]
    return out


def _rate(
    amp: np.ndarray,
    res: float,
    spec: Any,
    cfg: Any,
    avoid: np.ndarray,
    shaft: np.ndarray,
    shaft_hz: float = 0.0,
    bound: float = 0.0,
) -> tuple[int, float, tuple[int, float] | None]:
    """The cell (row of ``amp``) where family ``spec``'s joint statistic is most significant
    *and confirmed*, and its log10 p ((0, 0.0) when no cell's confirmed series beats
    ``bound``, a log10 p already reached); and the strongest cell and its log10 p, confirmed
    or not (None when the family has no line in the SES).

    The joint test (:func:`~bearingdiag.diagnose.joint.joint_test`) for all cells at once,
    with the families' own floor and confirmation: each line's floor is the region
    ±``floor_fraction`` of its frequency (≥ ``min_floor_bins`` a side) without the line's own
    search range and the ``avoid`` bins (other families' windows, shaft harmonics), fitted by
    :func:`~bearingdiag.diagnose.joint_null.weibull_floor_rows` (the Weibull law of
    :func:`~bearingdiag.diagnose.joint_null.weibull_floor`, row by row, through the order
    statistics at the median and 90 % rank rather than numpy's interpolated quantiles: see
    there); shaft bins count
    z = 1 and a line wholly on them is left out; one fundamental for all lines on the slip
    grid. A cell counts when its series passes the families' confirmation
    (:meth:`~bearingdiag.diagnose.joint.JointStatistic.passes`: without its strongest line,
    and by its series — the harmonics, the ball's read with and without its BSF line, the inner
    race's harmonics with its ±f_s sidebands at non-integer orders; methods.md §6), computed
    by the same code (:func:`~bearingdiag.diagnose.joint._summarise`). Each sideband counts
    at most what its carrier harmonic allows, the joint test's bound
    (:func:`~bearingdiag.diagnose.joint_lines.bound_sideband` on the (lines, cells) powers at
    each cell's fundamental, chosen on the unbounded sum as in the test;
    ``JointConfig.sideband_bound``): a line at 2·BSF ± FTF that no modulation of the
    carrier makes does not choose the band it is rated in. Left out, a rating and not the
    test: the second pass with the family's own sidebands out of the floor, and the mirror
    test. The lines counted are the same in every cell, so the cells are visited in
    decreasing order of their bounded sum (increasing p) and the first confirmed one is the
    best."""
    from bearingdiag.diagnose.joint import LineTerm, _off_comb, _summarise, family_lines

    jc = cfg.joint
    rows, n_a = amp.shape
    tol, g = cfg.tolerance, cfg.guard_bins
    f_lo, f_hi = spec.f_hz * (1 - tol) - g * res, spec.f_hz * (1 + tol) + g * res
    mod = float(spec.f_mod_hz or 0.0)
    top = (n_a - 3) * res
    lines = [(k, o) for k, o in family_lines(spec.fault, jc.n_harmonics, jc.sideband_harmonics)
             if k * f_lo + o * mod > 2 * res and k * f_hi + o * mod < top]  # fmt: skip
    if not lines or rows == 0:
        return 0, 0.0, None
    k_max = max(k for k, _ in lines)
    grid = np.arange(f_lo, f_hi + res / (4 * k_max), res / (2 * k_max))
    n_eff = max(1.0, max((k * (f_hi - f_lo)) / res + 1.0 for k, _ in lines))
    c = np.empty((len(lines), rows, grid.size))
    betas = np.empty((len(lines), rows))
    lams = np.empty((len(lines), rows))
    at = np.empty((len(lines), grid.size), dtype=int)  # each line's first bin per fundamental
    masked = np.zeros(len(lines), dtype=bool)
    for j, (k, o) in enumerate(lines):
        lo_hz, hi_hz = k * f_lo + o * mod, k * f_hi + o * mod
        i_lo, i_hi = max(math.floor(lo_hz / res) - 1, 1), min(math.ceil(hi_hz / res) + 2, n_a - 1)
        centre = 0.5 * (lo_hz + hi_hz)
        half = jc.floor_fraction * centre
        r_lo = max(1, min(int((centre - half) / res), i_lo - jc.min_floor_bins))
        r_hi = min(n_a - 1, max(int((centre + half) / res), i_hi + jc.min_floor_bins))
        idx = np.concatenate((np.arange(r_lo, i_lo), np.arange(i_hi + 1, r_hi + 1)))
        keep = idx[~avoid[idx]]
        idx = keep if keep.size >= 16 else idx
        lams[j], betas[j] = _sorted_floor(amp[:, idx], jc.beta_max)
        seg = amp[:, i_lo : i_hi + 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(lams[j][:, None] > 0, (seg / lams[j][:, None]) ** betas[j][:, None], 1.0)
        zm = shaft[i_lo : i_hi + 2]
        z[:, zm] = 1.0
        b = np.clip(np.floor((k * grid + o * mod) / res).astype(int) - i_lo, 0, seg.shape[1] - 2)
        c[j] = z[:, b] + z[:, b + 1]
        at[j] = i_lo + b
        masked[j] = bool(np.all(zm[b]))
    if masked.all():
        return 0, 0.0, None
    total = c[~masked].sum(axis=0)  # (rows, grid): the sum over the lines that count
    ib = np.argmax(total, axis=1)
    # each line's power at its cell's fundamental, a sideband's bounded by its carrier's as
    # the joint test bounds it (one rule: joint_lines.bound_sideband), the fundamental chosen
    # on the unbounded sum as there
    r_all = np.arange(rows)
    power = c[:, r_all, ib]  # (lines, rows)
    if jc.sideband_bound:
        power = _bounded(power, amp, at[:, ib], lams, betas, lines, shaft, grid[ib], mod, jc)
    s_best = power[~masked].sum(axis=0)
    side_conf = spec.fault == "inner" and mod > 0 and jc.sideband_confirm
    top_cell: tuple[int, float] | None = None  # the strongest cell, confirmed or not
    for r in np.argsort(-s_best, kind="stable"):
        f0 = float(grid[ib[r]])
        terms = [
            LineTerm(
                multiple=k,
                order=o,
                expected_hz=k * spec.f_hz + o * mod,
                at_hz=k * f0 + o * mod,
                power=float(power[j, r]),
                beta=float(betas[j, r]),
                masked=bool(masked[j]),
                confirms=bool(side_conf and o != 0 and _off_comb(k * f0, shaft_hz, tol, g * res)),
            )
            for j, (k, o) in enumerate(lines)
        ]
        st = _summarise(terms, n_eff, f0)
        if top_cell is None:
            top_cell = (int(r), st.log10_p)
        if st.log10_p >= bound:
            break
        if st.p_without_strongest < jc.confirm_p and st.p_confirm < jc.confirm_p:
            return int(r), st.log10_p, top_cell
    return 0, 0.0, top_cell


def _sorted_floor(region: np.ndarray, beta_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Each row's Weibull floor (λ, NaN where there is none; β) for the rating
    (:func:`~bearingdiag.diagnose.joint_null.weibull_floor_rows` through the order statistics
    at the median and 90 % ranks). ``region`` is a copy (fancy indexing) and is sorted in
    place first: a row's order statistics are the same whatever the order of its values, and
    sorted rows are read at their ranks directly (a fit 1.7–3.6× faster on 46 rows of
    107–897 bins than numpy's quantile; issue 16)."""
    from bearingdiag.diagnose.joint_null import weibull_floor_rows

    region.sort(axis=1)
    lam, beta = weibull_floor_rows(region, beta_max, interpolate=False, sorted_rows=True)
    return np.where(lam > 0, lam, np.nan), beta


def _bounded(
    power: np.ndarray,
    amp: np.ndarray,
    at: np.ndarray,
    lams: np.ndarray,
    betas: np.ndarray,
    lines: list[tuple[float, int]],
    shaft: np.ndarray,
    f0: np.ndarray,
    mod: float,
    jc: Any,
) -> np.ndarray:
    """The lines' powers (lines, rows) at each cell's fundamental ``f0`` (rows) with every
    sideband bounded as the joint test bounds it
    (:func:`~bearingdiag.diagnose.joint_lines.bound_lines`, all lines and cells at once):
    ``at`` (lines, rows) the first of each line's two bins, ``lams``/``betas`` (lines, rows)
    its floor in each cell; ``jc`` the JointConfig (its allowance's probability and which
    form of the bound)."""
    from bearingdiag.diagnose.joint_lines import bound_lines

    two = np.stack((at, at + 1), axis=-1)  # (lines, rows, 2)
    a2 = amp[np.arange(power.shape[1])[None, :, None], two]
    live2 = ~shaft[two]
    by_amp = jc.sideband_bound_amplitude
    return bound_lines(power, lines, a2, live2, lams, betas, f0, mod, jc.confirm_p, by_amp)


def select_cell(
    spec: np.ndarray,
    n: int,
    fs: float,
    specs: list[Any],
    *,
    f_lo_hz: float,
    alpha_max_hz: float,
    shaft_hz: float,
    shaft_unc_hz: float,
    cfg: Any,
    gate: bool = False,
) -> CellPick | None:
    """The cell of the kurtogram's tree whose squared envelope spectrum holds the most
    significant series of any family in ``specs``. With ``gate``, the cells are rated with
    isolated transients gated out; a cell that reading chooses for a family a healthy
    bearing's deterministic vibration mimics (:func:`read_ungated`: the outer race) gives way to
    the cell the record's own (ungated) rating chooses, so that family is read, and tested, on
    the band it is found in without the gate.

    Cells: the binary and ternary splits of [0, fs/2] at least ``MIN_WIDTH_FACTOR`` ×
    ``alpha_max_hz`` wide and at least half above ``f_lo_hz`` (the raw kurtogram band's
    floor, so no fault line examined and no low-frequency discrete part lies in them). Each is
    rated by each family's joint statistic in its SES up to ``alpha_max_hz`` (a single-
    precision batched FFT band method), with the families' own floor and confirmation
    (:func:`_rate`).

    Returns
    -------
    CellPick or None
        The band (clipped at ``f_lo_hz``), the number of cells M the maximum was taken over,
        the family that chose it, its rating, the number of readings the cells were rated on
        (2 where the gate changed a cell, else 1) and whether the band's SES is taken through
        the gate — the one decision, from the same :func:`read_ungated` as the fallback; None
        when no cell is eligible.
    """
    from bearingdiag.diagnose.detect import SESView, _shaft_mask, other_windows

    res = fs / n
    n_alpha = min(int(alpha_max_hz / res) + 2, n // 2)
    if n_alpha < 64:
        return None
    edges, amps = _tree_ses(spec, n, fs, f_lo_hz, n_alpha, MIN_WIDTH_FACTOR * alpha_max_hz, gate)
    if not edges:
        return None
    view = SESView(np.arange(n_alpha) * res, np.zeros(n_alpha), res)
    shaft = _shaft_mask(view, shaft_hz, shaft_unc_hz, cfg)
    avoid = [other_windows(view, specs, s.fault, cfg) | shaft for s in specs]
    # the gated reading first; a cell it chooses for a family a healthy bearing's vibration
    # mimics, or for one indistinguishable from it, gives way to the record's own rating
    # (the rotating load is the detection stage's finding, after the bands: the selection
    # reads the inner race through the gate on every record, and the band chain reads it
    # without under a rotating load, band_chain.band_evidence)
    plain = read_ungated(specs, False, res, cfg)
    got = _pick(amps[-1], res, specs, cfg, avoid, shaft, shaft_hz)
    if len(amps) > 1 and got.family in plain:  # the gate changed a cell
        got = _pick(amps[0], res, specs, cfg, avoid, shaft, shaft_hz)
    return CellPick(
        band_hz=edges[got.cell], cells=len(edges), family=got.family, log10_p=got.log10_p,
        readings=len(amps), gated=gate and got.family not in plain,
    )  # fmt: skip


def _pick(
    amp: np.ndarray,
    res: float,
    specs: list[Any],
    cfg: Any,
    avoid: list[np.ndarray],
    shaft: np.ndarray,
    shaft_hz: float,
) -> _Rated:
    """The best confirmed family's rating over the cells of ``amp`` × ``specs``
    (:func:`_rate`; ``avoid`` per family)."""
    best = strongest = _Rated(0.0, 0, "")
    for s, av in zip(specs, avoid, strict=True):
        j, lp, top = _rate(amp, res, s, cfg, av, shaft, shaft_hz, bound=best.log10_p)
        if lp < best.log10_p:
            best = _Rated(lp, j, s.fault)
        if top is not None and top[1] < strongest.log10_p:
            strongest = _Rated(top[1], top[0], s.fault)
    # nothing confirmed anywhere: the cell of the strongest series, confirmed or not (the
    # maximum over the same M cells, so the Bonferroni factor holds); the first cell when no
    # family has any
    return best if best.family else strongest


def searched(band: Any, specs: list[Any], shaft_force: bool, cfg: Any) -> dict[str, int]:
    """Each family's Bonferroni factor in ``band``: the number of (cell, reading) pairs its
    evidence there is one of — the one decision of the targeted band's multiplicity
    (review27 finding 4; methods.md §4 item 6).

    Bonferroni's bound P(p_chosen ≤ α/K) ≤ Σ_c P(p_c ≤ α/K) ≤ α holds for *any* rule that
    chooses the reported p-value among K candidates, each a valid p-value under the null —
    however the choice was made. So the factor counts the readings a family's reported
    p-value can come from, not the ratings that chose the cell. A family of
    :func:`read_ungated` (``shaft_force`` the record's) is read on the record's own SES of
    whichever cell is chosen (:func:`select_cell` and
    :func:`~bearingdiag.diagnose.band_chain.band_evidence`): one of M candidates, M exact
    even though the gated rating took part in the choice. Every other family is read on the
    chosen cell's SES as the band is — gated when a family read through the gate chose the
    cell, the record's when one of :func:`read_ungated` did — so where the gate changed a
    cell (``band.readings`` = 2: the rating's two readings differ, or the band's own gate
    took windows) its p-value is one of 2M, and where it changed none the two readings are
    one and M is exact. (The gate's decision reads the envelope's window peaks against their
    own 90 % quantile, not the SES lines the families test.)"""
    m = int(band.multiplicity)
    if m <= 1 or getattr(band, "readings", 1) <= 1:
        return {s.fault: m for s in specs}
    plain = read_ungated(specs, shaft_force, band.resolution_hz, cfg)
    return {s.fault: m if s.fault in plain else m * int(band.readings) for s in specs}


def with_multiplicity(ev: Any, m: int, p_level: float, cells: int | None = None) -> Any:
    """A family's evidence from a band chosen as the best of ``m`` (cell, reading) pairs
    (:func:`searched`; ``cells`` the band's cells, ``m`` when the readings are one): its
    p-value × m (Bonferroni), its significance and its joint statistic's grid factor
    accordingly, tested at the family-wise level ``p_level`` (the caller tested it at
    ``p_level / m``, the same decision)."""
    jt = getattr(ev, "joint", None)
    if m <= 1 or jt is None:
        return ev
    lp = min(0.0, jt.log10_p + math.log10(m))
    jt2 = replace(jt, n_eff=jt.n_eff * m, p_value=min(1.0, jt.p_value * m), log10_p=lp)
    notes = ev.notes
    of = f"{m} cells" if cells is None or cells == m else (
        f"{cells} cells x {m // cells} readings (the record's and with isolated transients "
        "gated out)")  # fmt: skip
    if ev.detected:
        notes = (*notes, f"in the targeted band, the best of {of} by the families' own "
                 f"series: p-value x {m} (Bonferroni over what was searched)")  # fmt: skip
    return replace(
        ev,
        joint=jt2,
        p_value=jt2.p_value,
        p_level=p_level,
        score_db=significance_db(lp) if ev.detected else 0.0,
        notes=notes,
    )


__all__ = [
    "MIN_WIDTH_FACTOR",
    "CellPick",
    "mimicked_families",
    "read_ungated",
    "searched",
    "select_cell",
    "targeted_cell",
    "with_multiplicity",
]
