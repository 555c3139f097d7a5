"""Classical bearing kinematics: FTF, BPFO, BPFI, BSF, BDF for general ring speeds.

Rigid bodies and pure rolling (Harris & Kotzalas, *Rolling Bearing Analysis*, 5th ed., Ch. 2;
Randall & Antoni, MSSP 25 (2011) 485), plus the in-plane ring bending natural frequencies used
as a hint for the demodulation band.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import ArrayLike

from bearingdiag.bearing.geometry import Bearing
from bearingdiag.errors import ParameterError

FAULT_KEYS = ("ftf", "bpfo", "bpfi", "bsf", "bdf")


@dataclass(frozen=True)
class FaultFrequencies:
    """Characteristic frequencies in Hz (arrays when the speed was an array)."""

    shaft_hz: float | np.ndarray
    ftf_hz: float | np.ndarray
    bpfo_hz: float | np.ndarray
    bpfi_hz: float | np.ndarray
    bsf_hz: float | np.ndarray
    bdf_hz: float | np.ndarray
    contact_angle_deg: float

    def as_dict(self) -> dict[str, float]:
        """Plain floats (scalar case) for JSON."""
        return {
            k: (float(v) if np.ndim(v) == 0 else np.asarray(v).tolist())
            for k, v in asdict(self).items()
        }

    def get(self, key: str) -> float:
        """Frequency of ``key`` in {'ftf','bpfo','bpfi','bsf','bdf','shaft'} (Hz)."""
        return getattr(self, f"{key}_hz")

    def multiples(self) -> dict[str, float]:
        """Each frequency as a multiple of the relative shaft speed |f_i − f_o|."""
        fs = np.asarray(self.shaft_hz, dtype=float)
        return {k: float(np.asarray(self.get(k)) / fs) for k in FAULT_KEYS}


def kinematic_frequencies(
    n_elements: int,
    element_diameter: float,
    pitch_diameter: float,
    contact_angle_deg: float = 0.0,
    *,
    f_inner_hz: ArrayLike = 1.0,
    f_outer_hz: ArrayLike = 0.0,
) -> FaultFrequencies:
    """Classical fault frequencies for arbitrary inner- and outer-ring speeds.

    Parameters
    ----------
    n_elements : int
        Number of rolling elements Z.
    element_diameter, pitch_diameter : float
        D and d_m in the same unit.
    contact_angle_deg : float
        Contact angle α.
    f_inner_hz, f_outer_hz : array_like
        Ring speeds in Hz (vectorised; broadcast together).

    Returns
    -------
    FaultFrequencies
        ``FTF = ½[f_i(1−γ) + f_o(1+γ)]``, ``BPFO = Z|FTF − f_o|``, ``BPFI = Z|f_i − FTF|``,
        ``BSF = (d_m/2D)|f_i − f_o|(1 − γ²)``, ``BDF = 2·BSF``, with γ = (D/d_m)cos α.

    References
    ----------
    Harris & Kotzalas (2007), Ch. 2.
    """
    if element_diameter <= 0 or pitch_diameter <= element_diameter:
        raise ParameterError("need 0 < element_diameter < pitch_diameter")
    gamma = element_diameter / pitch_diameter * math.cos(math.radians(contact_angle_deg))
    fi = np.asarray(f_inner_hz, dtype=float)
    fo = np.asarray(f_outer_hz, dtype=float)
    fs = np.abs(fi - fo)
    ftf = 0.5 * (fi * (1 - gamma) + fo * (1 + gamma))
    bpfo = n_elements * np.abs(ftf - fo)
    bpfi = n_elements * np.abs(fi - ftf)
    bsf = pitch_diameter / (2 * element_diameter) * fs * (1 - gamma**2)

    def out(a: np.ndarray) -> float | np.ndarray:
        return float(a) if a.ndim == 0 else a

    return FaultFrequencies(
        shaft_hz=out(fs),
        ftf_hz=out(np.abs(ftf)),
        bpfo_hz=out(bpfo),
        bpfi_hz=out(bpfi),
        bsf_hz=out(bsf),
        bdf_hz=out(2 * bsf),
        contact_angle_deg=float(contact_angle_deg),
    )


def characteristic_frequencies(
    bearing: Bearing,
    rpm: ArrayLike | None = None,
    *,
    f_inner_hz: ArrayLike | None = None,
    f_outer_hz: ArrayLike = 0.0,
    contact_angle_deg: float | None = None,
) -> FaultFrequencies:
    """Classical characteristic frequencies of ``bearing``.

    Parameters
    ----------
    bearing : Bearing
        Geometry (Z, D, d_m, α).
    rpm : array_like, optional
        Inner-ring (shaft) speed in rpm with a stationary outer ring. Give either ``rpm``
        or ``f_inner_hz``.
    f_inner_hz, f_outer_hz : array_like
        General ring speeds in Hz.
    contact_angle_deg : float, optional
        Override the nominal contact angle (e.g. the operating angle under load).

    Returns
    -------
    FaultFrequencies

    Examples
    --------
    >>> from bearingdiag.bearing.geometry import load_bearing
    >>> f = characteristic_frequencies(load_bearing("skf-6205"), 1797)
    >>> round(f.bpfo_hz, 2)
    107.36
    """
    if (rpm is None) == (f_inner_hz is None):
        raise ParameterError("give exactly one of rpm or f_inner_hz")
    fi = np.asarray(rpm, dtype=float) / 60.0 if rpm is not None else np.asarray(f_inner_hz, float)
    if not np.all(np.isfinite(fi)):
        raise ParameterError("speed must be finite")
    alpha = bearing.contact_angle_deg if contact_angle_deg is None else contact_angle_deg
    return kinematic_frequencies(
        bearing.n_elements,
        bearing.element_diameter_mm,
        bearing.pitch_diameter_mm,
        alpha,
        f_inner_hz=fi,
        f_outer_hz=f_outer_hz,
    )


# ---- ring natural frequencies ------------------------------------------------------------

STEEL_E_PA = 207.5e9
STEEL_RHO = 7850.0


def ring_constant(e_pa: float = STEEL_E_PA, rho_kg_m3: float = STEEL_RHO) -> float:
    """Constant C of f_n = C·h/D²·n(n²−1)/√(n²+1) in SI units (m/s).

    C = 2/(π√12)·√(E/ρ): 949.9 m/s for E = 210 GPa, ρ = 7860 kg/m³ — the seed paper's
    9.4×10⁵ is this constant with h and D in mm (an error of Guo et al. 2025).
    """
    return 2.0 / (math.pi * math.sqrt(12.0)) * math.sqrt(e_pa / rho_kg_m3)


def ring_natural_frequencies(
    thickness_m: float, neutral_diameter_m: float, modes: tuple[int, ...] = (2, 3, 4, 5, 6)
) -> dict[int, float]:
    """In-plane bending natural frequencies of a free thin ring (Hz).

    Parameters
    ----------
    thickness_m : float
        Radial thickness h of the ring.
    neutral_diameter_m : float
        Diameter of the ring's neutral axis.
    modes : tuple of int
        Circumferential mode numbers n ≥ 2.

    References
    ----------
    Hoppe (1871) thin-ring theory as used by the seed paper (Guo et al. 2025, eqs. 16–17),
    with the unit slip corrected.
    """
    if thickness_m <= 0 or neutral_diameter_m <= 0:
        raise ParameterError("ring thickness and diameter must be positive")
    c = ring_constant()
    return {
        n: c * thickness_m / neutral_diameter_m**2 * n * (n * n - 1) / math.sqrt(n * n + 1)
        for n in modes
    }


def bearing_ring_modes(bearing: Bearing) -> dict[str, dict[int, float]] | None:
    """Outer- and inner-ring bending modes estimated from the bearing's envelope dimensions.

    The outer raceway diameter is taken as d_m + D and the inner as d_m − D; ring thickness
    is half the difference to OD/bore. Returns ``None`` when OD is unknown.
    """
    if bearing.outer_diameter_mm is None:
        return None
    out: dict[str, dict[int, float]] = {}
    d_o_race = (bearing.pitch_diameter_mm + bearing.element_diameter_mm) * 1e-3
    h_o = (bearing.outer_diameter_mm * 1e-3 - d_o_race) / 2
    if h_o > 0:
        out["outer"] = ring_natural_frequencies(h_o, bearing.outer_diameter_mm * 1e-3 - h_o)
    if bearing.bore_mm is not None:
        d_i_race = (bearing.pitch_diameter_mm - bearing.element_diameter_mm) * 1e-3
        h_i = (d_i_race - bearing.bore_mm * 1e-3) / 2
        if h_i > 0:
            out["inner"] = ring_natural_frequencies(h_i, bearing.bore_mm * 1e-3 + h_i)
    return out or None
