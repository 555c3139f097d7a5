# 6204 deep groove ball bearing: the ball-bearing record of the University of Seoul multi-domain compound-fault data set.
name: uos-6204
designation: "6204 (University of Seoul compound-fault data set)"
type: deep_groove_ball
n_elements: 8
element_diameter_mm: 7.94
pitch_diameter_mm: 34.57
contact_angle_deg: 0.0
bore_mm: 20.0
outer_diameter_mm: 47.0
width_mm: 14.0
source:
  n_elements: "University of Seoul multi-domain compound-fault (rotor + bearing) vibration data set, data paper Table 2: 6204, 8 balls; transcribed as 'data paper, Table 2: 6204 8 x 7.94 on 34.57 mm; N204/NJ204 11 x 7.50 on 34; 30204 15 x 6.20 on 35.8 at 12.6 deg' in the public bearing_datasets loader for this data set"
  element_diameter_mm: "University of Seoul data paper, Table 2: ball diameter 7.94 mm"
  pitch_diameter_mm: "University of Seoul data paper, Table 2: pitch diameter 34.57 mm"
  bore_mm: "ISO 15 boundary dimensions of a 6204: d = 20 mm, D = 47 mm, B = 14 mm (github: gzalo/gzalo.com, content/articles/bearings/index.en.md, ball bearing size table: '6204 | 20 | 47 | 14')"
assumed: [inner_conformity, outer_conformity]
notes:
  - "The data paper's authors were not retrieved here; the geometry is as transcribed from its Table 2. The manufacturer is not given."
  - "Fault orders from this geometry: BPFO 3.081, BPFI 4.919, FTF 0.385 (x shaft speed)."
  - "The clearance class is not given by the source and the ISO 5753-1 row for bore 18-24 mm was not sourced, so clearance is left out."
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
