# SKF 6205-2RS JEM deep groove ball bearing: the CWRU drive-end test bearing.
name: skf-6205
designation: SKF 6205-2RS JEM
manufacturer: SKF
type: deep_groove_ball
n_elements: 9
element_diameter_mm: 7.94004      # 0.3126 in
pitch_diameter_mm: 39.0398        # 1.537 in (CWRU's value; (bore+OD)/2 would be 38.5 mm)
contact_angle_deg: 0.0
bore_mm: 25.0
outer_diameter_mm: 52.0
width_mm: 15.0
clearance_classes:                # ISO 5753-1 radial internal clearance, bore 24-30 mm (µm)
  C2: [1, 11]
  CN: [5, 20]
  C3: [13, 28]
  C4: [23, 41]
  C5: [30, 53]
source:
  n_elements: "CWRU Bearing Data Center, bearing information page (DE bearing)"
  element_diameter_mm: "CWRU Bearing Data Center: 0.3126 in"
  pitch_diameter_mm: "CWRU Bearing Data Center: 1.537 in"
  bore_mm: "SKF catalogue 6205-2RSH: d = 25 mm, D = 52 mm, B = 15 mm"
  clearance_classes: "ISO 5753-1 table for deep groove ball bearings, bore over 24 to 30 mm "
assumed: [inner_conformity, outer_conformity]
notes:
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
