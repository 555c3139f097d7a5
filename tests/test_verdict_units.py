"""Notes name the unit of the domain they were read in: Hz, or orders (multiples of the shaft
speed) in the order domain (docs/methods.md §2a: there every frequency of the detection is an
order; the JSON's ``_hz`` fields are converted back, the notes are not)."""

from __future__ import annotations

from bearingdiag.diagnose.detect import DetectionConfig, family_specs
from bearingdiag.diagnose.joint import JointEvidence
from bearingdiag.diagnose.verdict import ball_from_cage, coincident_share


def _ev(fault, found):
    return JointEvidence(
        fault=fault, expected_hz=found, found_hz=found, apparent_slip=0.0, margin_db=20.0,
        p_value=1e-20, detected=True, score_db=200.0, band_method="kurtogram",
    )  # fmt: skip


def test_order_domain_notes_say_orders_and_hz_notes_say_hz():
    """The paper-train roller bearing (2·BSF 0.9 % from BPFO, both within the slip window) at
    600 rpm: in Hz its series is at 58.02 Hz; in the order domain the same series is at
    5.802 orders. Each note says its own unit and never the other's."""
    cfg = DetectionConfig()
    hz = family_specs(bpfo_hz=58.21, bpfi_hz=81.79, bdf_hz=57.70, ftf_hz=4.16, shaft_hz=10.0)
    orders = family_specs(
        bpfo_hz=5.821, bpfi_hz=8.179, bdf_hz=5.770, ftf_hz=0.416, shaft_hz=1.0, unit="orders"
    )
    note_hz = coincident_share(_ev("ball", 58.02), hz, 1.0, cfg).notes[-1]
    note_ord = coincident_share(_ev("ball", 5.802), orders, 0.01, cfg).notes[-1]
    assert "58.21 Hz" in note_hz and "58.02 Hz" in note_hz and "orders" not in note_hz
    assert "5.821 orders" in note_ord and "5.802 orders" in note_ord and "Hz" not in note_ord


def test_cage_rate_note_in_orders():
    """A ball read from its cage-rate series in the order domain names the FTF series' order
    (0.416 × the shaft speed), not "0.42 Hz"."""
    won, _, _ = ball_from_cage(_ev("ball", 5.77), _ev("cage", 0.416), unit="orders")
    assert "found 0.416 orders" in won.notes[-1] and "Hz" not in won.notes[-1]
    hz, _, _ = ball_from_cage(_ev("ball", 57.7), _ev("cage", 4.16))
    assert "found 4.16 Hz" in hz.notes[-1]


def test_order_domain_at_one_revolution_per_second_says_orders():
    """In the order domain every frequency is divided by the mean shaft frequency; at 60 rpm
    that is 1 Hz, so the division leaves the numbers as they are and only the declared unit
    says they are orders. A ball series at 2·BSF = 4.000 orders (its harmonics on the shaft
    comb: undecidable) must be noted in orders there, as at any other speed."""
    from types import SimpleNamespace

    import numpy as np

    from bearingdiag.diagnose.bands import Band
    from bearingdiag.diagnose.config import AnalysisConfig
    from bearingdiag.diagnose.families import detect_families

    res = 0.01  # orders: 100 revolutions
    n = 4000
    amp = np.random.default_rng(3).rayleigh(1.0, n)
    band = Band(
        method="kurtogram", center_hz=3000.0, bandwidth_hz=1000.0, level=None, kurtosis=10.0,
        null_sigma=1.0, alpha_hz=np.arange(n) * res, amplitude=amp, dc=1.0, resolution_hz=res,
    )  # fmt: skip
    fr = SimpleNamespace(bpfo_hz=3.05, bpfi_hz=4.95, bdf_hz=4.0, ftf_hz=0.38, shaft_hz=1.0)
    _, evidence, _ = detect_families(
        {"kurtogram": band}, SimpleNamespace(corrected=fr), test_cage=False, resolved=True,
        short=False, refined=True, opts=AnalysisConfig(), per=1.0, unit="orders",
    )  # fmt: skip
    ball = next(e for e in evidence if e.fault == "ball")
    note = next(t for t in ball.notes if t.startswith("undecidable"))
    assert "of 4.000 orders" in note and "Hz" not in note, note
