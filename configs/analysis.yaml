# Analysis configuration of bearingdiag (shipped in the wheel as bearingdiag/_configs/analysis.yaml).
#
# Every knob of the analysis: read and validated by bearingdiag.diagnose.config.AnalysisConfig
# (unknown keys, at any depth, are errors). `bearingdiag analyze|batch --config FILE` and
# `analyze(..., config=load_analysis_config(FILE))` use another file; a call may override any
# field (`analyze(rec, drs=True)`). The numbers below are the code's defaults (a test checks
# that this file and the defaults agree).
#
# Method: physics.md §5.2 (envelope severity), §5.3 (clearance transmission factor T, novel [N]),
# §5.4 (load zone from the inner-race sideband decay, novel [N], experimental), §3.8 (what the
# model shows: clearance does NOT attenuate fault lines in realistic ranges).
schema: bearingdiag.analysis/1

# ---- bands (docs/methods.md) ----------------------------------------------------------------
bands: [kurtogram, kurtogram-low, kurtogram-cpw, cpw, targeted]  # kurtogram band above the
                           # floor (Antoni 2007), its most impulsive band below the floor (shaft
                           # lines removed), kurtogram of the pre-whitened record, pre-whitened
                           # full band, the kurtogram tree's cell holding the strongest fault
                           # series (p-values x the cells searched; docs/methods.md §4, item 6)
nlevel: null               # kurtogram depth: null = from record length and fault frequencies
drs: false                 # discrete/random separation before the kurtogram (Antoni & Randall 2004)
impulsive_z: 3.0           # a band counts when its kurtosis is 3 σ above its Gaussian null
min_band_factor: 15.0      # bands start above 15 × the highest fault frequency (direct response
                           # to the kinematic forcing below; VC harmonics reach 15–22 × BPFO)
cpw_low_band: true         # the pre-whitened band starts above the examined cyclic frequencies
kurtogram_max_samples: 262144   # 2^18: band selection sees ≤ 5.2 s at 50 kHz
segment_max_samples: 524288     # 2^19: speed estimate and trend bands see ≤ 10.5 s at 50 kHz

# ---- speed check (issue 12.5) -------------------------------------------------------------
speed_tolerance: 0.01          # warn when a confident estimate disagrees by more than 1 %
speed_confidence_min: 0.3      # an estimate is trusted from this comb confidence (dsp.speed)
speed_confidence_refine: 0.5   # ... and refines an agreeing given speed from this one
speed_refine_max: 0.05         # ... up to this disagreement (a motor's slip, 1-5 %); beyond, the given one
speed_search_max_rpm: 6000.0   # the tacholess search spans [max(120, 3 bins), 6000] rpm
mains_hz: [50.0, 60.0]         # supplies whose lines may be electrical: [50.0] / [60.0] / 16.7 where known, [] for none

# ---- what a record must hold ----------------------------------------------------------------
min_periods: 20            # a verdict needs 20 periods of the slowest race frequency (cage: of FTF)
min_resolved_periods: 5    # per-family statistics from 5 periods on (fundamental ≥ 5 bins)
fs_per_fault: 12.0         # fs ≥ 12 × the highest fault frequency (3 harmonics ± 3 sidebands)

# ---- ISO 10816-3 and reporting --------------------------------------------------------------
iso_group: 2               # 1 (300 kW–50 MW) or 2 (15–300 kW)
iso_support: rigid         # rigid | flexible
iso_band_hz: [10.0, 1000.0]
keep_artifacts: true       # keep the arrays plots and reports draw
filtered_max_samples: 131072   # band-passed start of the record kept for plots (2^17)

detection:                 # family detection (physics.md §4.6; docs/methods.md)
  p_fa: 1.0e-3             # family-wise false-alarm probability per recording
  tolerance: 0.02          # ±2 % slip window (Randall & Antoni 2011)
  guard_bins: 2
  floor_fraction: 0.10     # local median floor over ±10 %
  min_floor_bins: 30
  n_harmonics: 3           # rule: harmonic 1 and one of 2–3
  n_sidebands: 3
  shaft_guard_bins: 1.0
  harmonic_consistency: 0.005
  line_p: 0.01             # discrete lines out before any envelope: a bin > log2(1/line_p) x local median
  carrier_gate: false      # ablation: race series must also ring the whitened carriers above its band
  load_zone_rule: false    # option: BPFO series at low carriers only + first lines k=1-3 in the spectrum = varying compliance
  random_carrier: false    # option: a series carried by the random part counts in a non-impulsive band
  flat_comb_ungated: null  # a BPFO series below the floor without first harmonics counts in a non-impulsive band: null = point (ball) contacts only, true = all, false = never
  carrier_gap_octave: false # option: carriers above a band start an octave above its top (not the band's own mode)
  statistic: joint         # one harmonic-sum test per family (diagnose/joint.py); "rule": §4.6
  joint:                   # the joint test (docs/methods.md §6)
    n_harmonics: 4         # harmonics 1..4 pooled
    sideband_harmonics: 2  # ±1 sidebands of harmonics 1..2 (inner ±f_s, ball ±FTF)
    confirm_p: 0.01        # the sum without its strongest line, and the series without it
    sideband_confirm: true # the series: harmonics, + inner ±f_s sidebands at non-integer orders
    beta_max: 2.0          # Weibull shape of the local floor capped at Rayleigh
    floor_fraction: 0.1
    min_floor_bins: 30
    mirror_ratio: 0.25     # a line near n*f_s with a mirror image >= 1/4 of its power is the shaft's
    mirror_window: 0.02
    sideband_bound: true   # a sideband counts at most (sqrt(carrier) + noise allowance)^2 (methods.md §6)
    sideband_bound_amplitude: false  # the bound on the two lines' amplitudes, each in its own floor (methods.md §6)

severity:
  # ---- raw severity: SES content H_{K,M} (physics.md §5.2) -------------------------------
  harmonics: 3             # K (physics.md §5.2)
  sidebands: 3             # M: ±f_s (inner) or ±FTF (ball); none for outer/cage
  search_bins: 1           # a line is the largest bin within ±1 bin of its predicted frequency
  line_p_fa: 0.01          # per-line false alarm for counting a line in the net content:
                           # threshold √(ln(3/0.01)/ln 2) = 2.87 × the local median (Rayleigh
                           # null of physics.md §4.6 with W_b = 3 bins)

  uncertainty:
    repeatability_db: 1.0  # record-to-record repeatability of SES line content; physics.md §5.3
                           # "typically ±1–2 dB" (lower end). Added in quadrature to the
                           # statistical part (noise on the counted lines).
    coverage: 1.0          # k; |T − 1| below 10^(u/10) − 1 ⇒ "compensation not significant"

  # ---- transmission factor T = G(P_d)/G(P_ref) (physics.md §5.3, [N]) ----------------------
  transmission:
    method: simulator      # simulator (default; the only one validated for inner/ball) |
                           # quasi_static (outer only, ΔQ(ψ_d)²: within 1 % of the simulator at
                           # 1 kN, 7 % low at 200 N / 40 µm; benchmarks/clearance_sweep.py)
    preset: cwru6205       # physics.md §3.4 (Sawalhi-type values, k_s = 0)
    fs_hz: 50000.0         # simulator output rate (resonator 15 kHz must be < 0.45·fs)
    seed: 0                # common random numbers: same slip jitter at P_d and P_ref
    duration_s: null       # null: periods_of_spacing / (line spacing), clamped below
    min_duration_s: 0.5
    max_duration_s: 4.0
    periods_of_spacing: 30.0  # ≥ 30 periods of the smallest line spacing (BPFO, f_s or FTF)
    defect_width_mm: 0.1778   # unknown defect: CWRU 0.007 in (physics.md §3.3). T depends on W:
                              # T_IR(40 µm) = 1.075 / 1.10 / 1.30 for W = 0.18 / 0.36 / 0.53 mm
                              # (benchmarks/clearance_sweep.py --widths); give it when known
    defect_angle_deg: 0.0     # unknown outer-race defect position: on the load line (ψ_d = 0)
    assumed_radial_load_n: 1000.0  # unknown load: a bearing load of 1000 N (≈ the cwru6205
                                   # preset's F_r, physics.md §3.4); flagged as assumed. Loads
                                   # are those the bearing carries; T's model runs at
                                   # F_r = load − m_s·g of the preset
    band_factor: [0.6667, 1.3333]  # SES band of the simulated signal: f_r·[2/3, 4/3]
                                   # (10–20 kHz for the 15 kHz resonator, physics.md §3.8)

  # ---- classes ------------------------------------------------------------------------------
  # [N] heuristic, no published standard exists for SES-based severity classes.
  # good    : no fault family detected (§4.6 rule) and ISO zone A/B
  # watch   : a family is detected, cyclic fraction η below eta_warning
  # warning : η ≥ eta_warning (or ISO zone C)
  # alarm   : η ≥ eta_alarm (or ISO zone D)
  # η_op = (H_{K,M}/SES DC) / ceiling. The ceiling is the same ratio for the noise-free model
  # at this operating point and clearance (computed with T); with only the fault's impacts in
  # the band, η_op = 1. For Gaussian background of power P_n and fault impacts of power P_s in
  # the band, SES lines scale with P_s and the DC with P_s + P_n, so η_op ≈ P_s/(P_s + P_n):
  # the share of the band's envelope power carried by the fault. Clearance changes P_s (by the
  # model's T_dc; outer race: T_dc = T, inner/ball: T_dc ≈ 1) but not the background, so the
  # classes act on the share at the reference clearance, η = η_op/(η_op + T_dc·(1 − η_op)):
  # one defect gets one η whatever its clearance (tests/test_severity.py).
  # eta_warning = 1/4 : the fault carries a quarter of the band power (background 3× the fault)
  # eta_alarm   = 1/2 : the fault dominates the band (background no larger than the fault)
  # These are trend-style boundaries for one machine and sensor; they say nothing about the
  # remaining life. They were set from this interpretation, not fitted to the CWRU records
  # (docs/paper-notes.md reports where the CWRU records fall).
  classes:
    eta_warning: 0.25
    eta_alarm: 0.5
  # Ceilings used when T is not simulated (quasi-static T, cage, or no clearance): noise-free
  # H_{3,M}/DC of the cwru6205 model, 6205, 1797 rpm, 1 kN, P_d = 12.5 µm, W = 0.178 mm
  # (reproduce: python benchmarks/clearance_sweep.py --ceilings). Cage: 2K = 6, the ideal
  # short-pulse train (each SES harmonic = 2 × DC, physics.md §4.1).
  ceilings:
    outer: 5.2
    inner: 23.2
    ball: 28.7
    cage: 6.0

  # ISO 10816-3 zones (physics.md §5.1): A newly commissioned, B unrestricted long-term
  # operation, C restricted operation, D damage may occur. The worse of this and the envelope
  # class is reported.
  iso_zone_class: {A: good, B: good, C: warning, D: alarm}

  # gE-like envelope bands (SKF enveloping band definitions, physics.md §5.2): reported as
  # TREND VALUES ONLY (peak-to-peak and RMS of the band envelope in g), not vendor gE.
  envelope_bands_hz:
    ENV1: [5.0, 100.0]
    ENV2: [50.0, 1000.0]
    ENV3: [500.0, 10000.0]
    ENV4: [5000.0, 40000.0]

  # ---- load-zone estimate (physics.md §5.4, [N] experimental) -------------------------------
  load_zone:
    enabled: true
    m_e: 0.3333333333      # A ∝ Q^{m_e}·|cos(ψ − ψ_sensor)|; 1/3 is the small-defect limit of the
                           # force drop ΔQ ≈ nKδ^{n−1}Δ ∝ Q^{1/3}; fits the simulator with RMS
                           # error 0.009 on r_1..r_3 (benchmarks/clearance_sweep.py --load-zone).
                           # physics.md's 0.55 is for the form without the sensor projection
                           # (RMS 0.07 on our simulator).
    model_sigma: 0.02      # model error per sideband ratio (≈ 2× the calibration RMS)
    confidence: 0.95       # interval: χ² ≤ χ²_min + 3.84 (profile likelihood, 1 parameter)
    sensor_angle_deg: 0.0  # sensor axis from the load line (vertical sensor, vertical load: 0)
    use_for_clearance: false  # never replace a default clearance by the estimate unless asked
stream:                    # long recordings (bearingdiag.diagnose.streaming)
  above_samples: 2097152   # 2^21: records longer than this (42 s at 50 kHz) are analysed block-wise
  block_samples: 524288    # 2^19: samples per block (10.5 s at 50 kHz)
