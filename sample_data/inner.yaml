fs: 50000.0
unit: m/s^2
rpm: 1797.0
bearing: skf-6205
radial_load_n: 1032.00694427
external_radial_load_n: 1000.0
axial_load_n: 0.0
clearance_um: 20.0
generator: bearingdiag simulate 0.1.0
truth:
  fault: inner
  defect_width_mm: 0.1778
  defect_depth_mm: 0.2794
  defect_angle_deg: 0.0
  defect_angle_reference: degrees from the load line (-y, gravity and F_r)
  profile: ballpath
  defect_drop_um: 1.2495992236898068
  defect_drop_geometric_um: 1.2495992236898068
  defect_drop_inner_um: null
  defect_drop_flat_um: 0.9954862938933371
  defect_angular_extent_mrad: 11.434171839268215
  defect_traversal_us: 100.9843480628993
  preset: cwru6205
  seed: 3
  step_us: 5.0
  internal_rate_hz: 200000.0
  step_limit_us: 27.494902539539677
  natural_frequencies_hz:
  - 186.09886617828425
  - 191.8258957764447
  - 662.8241213482011
  - 1095.318131899642
  - 16092.100750646145
  transient_discarded_s: 0.1
  slowest_decay_rate_1_s: 165.75000474829383
  duration_s: 2.0
  snr_db: null
  noise_rms: 0.01
  noise_unit: m/s^2
  slip_model: jitter
  rpm: 1797.0
  bearing: skf-6205
  expected_hz:
    shaft: 29.95
    ftf: 11.929336369551073
    bpfo: 107.36402732595965
    bpfi: 162.18597267404033
    bsf: 70.58381493640968
    bdf: 141.16762987281936
  contact_constant_n_m15: 9281710720.971022
  load_exponent: 1.5
  clearance_um: 20.0
  radial_load_n: 1000.0
  static:
    applied_load_n: 1032.00694427
    bearing_load_n: 1032.00694427
    bearing_load_fraction: 1.0
    rel_disp_y_um: -26.10055939033652
    rel_disp_x_um: -2.9046058404553684e-15
    vc_peak_to_peak_um: 0.31574229297064715
    ball_on_load_line:
      cage_phase_deg: 0.0
      x_s_um: 1.4058498215478137e-15
      y_s_um: -99.24799532795714
      x_h_um: 3.764464825219073e-15
      y_h_um: -73.30530708410595
      y_b_um: -73.30641111333163
      bearing_load_n: 1032.0069442699998
      max_ball_load_n: 590.8406391631744
      loaded_balls: 3
    balls_straddling:
      cage_phase_deg: 20.0
      x_s_um: 2.196100560589134e-15
      y_s_um: -99.56373762092782
      x_h_um: 5.646697237828611e-15
      y_h_um: -73.30530708410598
      y_b_um: -73.30641111333166
      bearing_load_n: 1032.00694427
      max_ball_load_n: 521.781511270021
      loaded_balls: 4
  params:
    name: cwru6205
    shaft_mass_kg: 3.2638
    shaft_stiffness_n_m: 0.0
    shaft_damping_ns_m: 1376.8
    housing_mass_kg: 6.638
    housing_stiffness_n_m: 15100000.0
    housing_damping_ns_m: 2210.7
    resonator_mass_kg: 1.0
    resonator_stiffness_n_m: 8882600000.0
    resonator_damping_ns_m: 9424.8
    contact_constant_n_m15: null
    clearance_um: 20.0
    radial_load_n: 1000.0
    unbalance_kg_m: 0.0
    slip_model: jitter
    slip_jitter_rad: 0.01
    slip_walk_std: 0.01
    mean_slip: 0.0
    gravity_m_s2: 9.80665
    reference: 'preset cwru6205: Sawalhi & Randall 2008 (MSSP 22:1924) values, k_s = 0,
      K from geometry'
    resonator_frequency_hz: 14999.962881799322
    resonator_damping_ratio: 0.05000024064968093
warnings: []
