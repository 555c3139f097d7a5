# NSK 6203ZZ deep groove ball bearing: test bearing of the University of Ottawa constant load and speed (UORED-VAFCLS) data set.
name: nsk-6203zz
designation: NSK 6203ZZ
manufacturer: NSK
type: deep_groove_ball
n_elements: 8
element_diameter_mm: 6.77
pitch_diameter_mm: 28.50
contact_angle_deg: 0.0
bore_mm: 17.0
outer_diameter_mm: 40.0
width_mm: 12.0
clearance_classes:                # ISO 5753-1 radial internal clearance, bore over 10 incl. 18 mm (µm)
  C2: [0, 9]
  CN: [3, 18]
  C3: [11, 25]
  C4: [18, 33]
  C5: [25, 45]
source:
  n_elements: "Sehri, Dumond, Bouchard, University of Ottawa constant load and speed rolling-element bearing vibration and acoustic fault signature data set (UORED-VAFCLS), Data in Brief (2023), Table 2: NSK 6203ZZ (and FAFNIR 203KD), 8 balls; transcribed as 'Sehri et al. (2023), Table 2: NSK 6203ZZ and FAFNIR 203KD, 8 balls of 6.77 mm, pitch 28.50 mm' in the public bearing_datasets Ottawa loader"
  element_diameter_mm: "Sehri et al. 2023, Table 2: ball diameter 6.77 mm"
  pitch_diameter_mm: "Sehri et al. 2023, Table 2: pitch diameter 28.50 mm"
  bore_mm: "ISO 15 boundary dimensions of a 6203: d = 17 mm, D = 40 mm, B = 12 mm (as cited for skf-6203)"
  clearance_classes: "ISO 5753-1 table for deep groove ball bearings, bore over 10 incl. 18 mm: C2 0-9, CN 3-18, C3 11-25, C4 18-33, C5 25-45 um (as cited for skf-6203)"
assumed: [inner_conformity, outer_conformity]
notes:
  - "The source gives one geometry for two bearings, NSK 6203ZZ and FAFNIR 203KD (an insert bearing of the same size class); this entry is the NSK one."
  - "Compared with the CWRU SKF 6203 (skf-6203: 6.746 mm on 28.499 mm) the balls are 0.4 % larger; BPFO 3.050 vs 3.053 (x shaft speed). Fault orders: BPFO 3.050, BPFI 4.950, FTF 0.381."
  - "The clearance class fitted is not given by the source; the ISO table is for reference only."
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
