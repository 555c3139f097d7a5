# SKF 6206 deep groove ball bearing: test bearing of the HAUST laser-Doppler (LDV) bearing data set.
name: skf-6206
designation: SKF 6206
manufacturer: SKF
type: deep_groove_ball
n_elements: 9
element_diameter_mm: 9.525
pitch_diameter_mm: 46.0
contact_angle_deg: 0.0
bore_mm: 30.0
outer_diameter_mm: 62.0
width_mm: 16.0
clearance_classes:                # ISO 5753-1 radial internal clearance, bore over 24 incl. 30 mm (µm)
  C2: [1, 11]
  CN: [5, 20]
  C3: [13, 28]
  C4: [23, 41]
  C5: [30, 53]
source:
  n_elements: "Public bearing_datasets loader for the HAUST-LDV data set (6206 test bearing): 'SKF 6206: 9 balls of 9.525 mm on a 46 mm pitch (from published studies of this bearing)'"
  element_diameter_mm: "HAUST-LDV loader, as above: 9.525 mm (3/8 in) balls"
  bore_mm: "ISO 15 boundary dimensions of a 6206: d = 30 mm, D = 62 mm, B = 16 mm (github: gzalo/gzalo.com, content/articles/bearings/index.en.md, ball bearing size table: '6206 | 30 | 62 | 16')"
  clearance_classes: "ISO 5753-1 table for deep groove ball bearings, bore over 24 incl. 30 mm (a 30 mm bore is in this row; as in skf-6205.yaml)"
  pitch_diameter_mm: "ASSUMED: 46 mm equals (bore + OD)/2 = (30 + 62)/2 for the 6206 boundary dimensions; the manufacturer does not publish it"
assumed: [pitch_diameter_mm, inner_conformity, outer_conformity]
notes:
  - "Secondary source only: the ball count and size are quoted by the loader from unnamed published studies, not from an SKF document; treat this entry as less certain than the data-set entries."
  - "The pitch diameter is the ring mean (bore 30 mm, OD 62 mm), as for most catalogue-derived entries; real d_m may differ by a few tenths of a mm (cf. skf-6205: 39.04 mm vs 38.5 mm ring mean)."
  - "The clearance class fitted is not given by the source; the ISO table is for reference only."
  - "Fault orders from this geometry: BPFO 3.568, BPFI 5.432, FTF 0.396 (x shaft speed)."
