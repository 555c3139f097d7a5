# ISO 10816-3 evaluation zones for broadband RMS vibration velocity on bearing housings.
# Read by bearingdiag.dsp.velocity (shipped in the wheel as bearingdiag/_configs/iso10816.yaml).
# Boundaries are mm/s RMS; a value on a boundary belongs to the lower zone (inclusive upper).
schema: bearingdiag.iso10816/1
default_edition: "10816-3:2009"
editions:
  "10816-3:2009":
    title: >-
      ISO 10816-3:2009 Mechanical vibration - Evaluation of machine vibration by measurements on
      non-rotating parts - Part 3: Industrial machines with nominal power above 15 kW and nominal
      speeds between 120 r/min and 15 000 r/min when measured in situ
    source: "ISO 10816-3:2009, Annex A, Tables A.1 (group 1) and A.2 (group 2)"
    corroboration: >-
      Beckhoff TF3600 TwinCAT 3 Condition Monitoring ISO 10816-3 sample (2.3/4.5/7.1 set and
      the 10-1000 Hz band), https://infosys.beckhoff.com/content/1033/tf3600_tc3_condition_monitoring/7876603787.html
    status: "superseded by ISO 20816-3:2022; values not yet re-checked against 20816-3"
    quantity: "broadband RMS velocity, mm/s"
    band_hz:
      above_600_rpm: [10.0, 1000.0]
      from_120_to_600_rpm: [2.0, 1000.0]
    excludes: "pumps with integral or separate drivers (ISO 10816-7)"
    groups:
      "1": "large machines, 300 kW - 50 MW; electrical machines with shaft height H >= 315 mm"
      "2": "medium machines, 15 kW - 300 kW; electrical machines with 160 mm <= H < 315 mm"
    supports:
      rigid: "lowest natural frequency of machine + support >= 1.25 x the main excitation frequency"
      flexible: "any other support"
    zones:
      # zone A up to ab, B up to bc, C up to cd, D above cd (mm/s RMS)
      - {group: 1, support: rigid, ab: 2.3, bc: 4.5, cd: 7.1}
      - {group: 1, support: flexible, ab: 3.5, bc: 7.1, cd: 11.0}
      - {group: 2, support: rigid, ab: 1.4, bc: 2.8, cd: 4.5}
      - {group: 2, support: flexible, ab: 2.3, bc: 4.5, cd: 7.1}
    zone_meaning:
      A: "newly commissioned machines"
      B: "unrestricted long-term operation"
      C: "unsatisfactory for long-term continuous operation; limited period until remedial action"
      D: "severe enough to cause damage"
