# SKF 6203-2RS JEM deep groove ball bearing: the CWRU fan-end test bearing.
name: skf-6203
designation: SKF 6203-2RS JEM
manufacturer: SKF
type: deep_groove_ball
n_elements: 8
element_diameter_mm: 6.74624      # 0.2656 in
pitch_diameter_mm: 28.4988        # 1.122 in (CWRU's value; (bore+OD)/2 would be 28.5 mm)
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
  n_elements: "CWRU Bearing Data Center, bearing information page (FE bearing); ../shared/data/real/cwru_294_fe.yaml (bearing.n_balls = 8)"
  element_diameter_mm: "CWRU Bearing Data Center: 0.2656 in (cwru_294_fe.yaml: ball_diameter_in 0.2656, 6.74624 mm)"
  pitch_diameter_mm: "CWRU Bearing Data Center: 1.122 in (cwru_294_fe.yaml: pitch_diameter_in 1.122, 28.4988 mm)"
  contact_angle_deg: "CWRU Bearing Data Center / cwru_294_fe.yaml: 0 deg"
  bore_mm: "ISO 15 boundary dimensions of a 6203: d = 17 mm, D = 40 mm, B = 12 mm (e.g. https://designparams.com/parts/bearings/deep-groove/)"
  outer_diameter_mm: "ISO 15 boundary dimensions of a 6203: D = 40 mm"
  width_mm: "ISO 15 boundary dimensions of a 6203: B = 12 mm"
  clearance_classes: "ISO 5753-1 table for deep groove ball bearings, bore over 10 incl. 18 mm: C2 0-9, CN 3-18, C3 11-25, C4 18-33, C5 25-45 um (http://en.shjfbearing.com/news/eventsPage/2525 and https://www.ktaiballbearing.com/bearing-technical-info/internal-clearance/, which agree)"
  defect_multiples: "CWRU published (FE) multiples of shaft speed: BPFI 4.9469, BPFO 3.0530, FTF 0.3817, ball (2xBSF) 3.9874"
assumed: [inner_conformity, outer_conformity]
notes:
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
  - "The fitted clearance class of the CWRU bearings is not published."
