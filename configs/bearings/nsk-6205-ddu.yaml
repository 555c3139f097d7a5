# NSK 6205 DDU deep groove ball bearing: the KAIST varying-load test bearing (housing A).
name: nsk-6205-ddu
designation: NSK 6205 DDU
manufacturer: NSK
type: deep_groove_ball
n_elements: 9
element_diameter_mm: 7.90
pitch_diameter_mm: 38.5
contact_angle_deg: 0.0
bore_mm: 25.0
outer_diameter_mm: 52.0
width_mm: 15.0
clearance_classes:                # ISO 5753-1 radial internal clearance, bore over 24 incl. 30 mm (µm)
  C2: [1, 11]
  CN: [5, 20]
  C3: [13, 28]
  C4: [23, 41]
  C5: [30, 53]
source:
  n_elements: "Jung, Kim, Yun, Bae, Park, 'Vibration, acoustic, temperature, and motor current dataset of rotating machine under varying operating conditions for fault diagnosis', Data in Brief 48 (2023) 109049 (KAIST data set), Table 1: NSK 6205 DDU, 9 balls; transcribed the same way in the public bearing_datasets loader for the KAIST varying-load set ('NSK 6205 DDU in housing A (Jung et al. 2023, Table 1): 9 balls of 7.90 mm, pitch 38.5 mm')"
  element_diameter_mm: "Jung et al. 2023, Table 1: ball diameter 7.90 mm"
  pitch_diameter_mm: "Jung et al. 2023, Table 1: pitch diameter 38.5 mm"
  bore_mm: "ISO 15 boundary dimensions of a 6205: d = 25 mm, D = 52 mm, B = 15 mm (as cited for skf-6205: SKF catalogue 6205-2RSH)"
  clearance_classes: "ISO 5753-1 table for deep groove ball bearings, bore over 24 to 30 mm (as in skf-6205.yaml)"
assumed: [inner_conformity, outer_conformity]
notes:
  - "Test bearing of the KAIST rotating-machine data set (housing A); the data paper's ball-spin value is the ball-defect frequency 2 x BSF (per the loader's note)."
  - "Same nominal size as SKF 6205 (skf-6205, CWRU) but a different internal design: 7.90 mm balls on 38.5 mm against 7.94 mm on 39.04 mm. Fault orders from this geometry: BPFO 3.577, BPFI 5.423, FTF 0.397 (x shaft speed), about 0.2 % off the CWRU 6205."
  - "The clearance class fitted is not given by the source; the ISO table is for reference only."
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
