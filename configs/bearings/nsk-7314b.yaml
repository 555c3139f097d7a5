# NSK 7314 (B, 40 deg) single-row angular contact ball bearing, 70 x 150 mm.
name: nsk-7314b
designation: NSK 7314 B
manufacturer: NSK
type: angular_contact_ball
n_elements: 12
element_diameter_mm: 25.4
pitch_diameter_mm: 110.0          # DERIVED: (bore + OD) / 2
contact_angle_deg: 40.0
bore_mm: 70.0
outer_diameter_mm: 150.0
source:
  n_elements: "blog.csdn.net/wzbd1/article/details/134879441 (MATLAB fault-frequency example, 'NSK7314' parameters): 12 balls"
  element_diameter_mm: "same source: ball diameter 25.4 mm"
  contact_angle_deg: "same source: contact angle 40 deg (7314 B series)"
  bore_mm: "same source: inner diameter 70 mm"
  outer_diameter_mm: "same source: outer diameter 150 mm"
  pitch_diameter_mm: "DERIVED as (bore + OD)/2 = 110 mm, as the same source does; the true pitch diameter is not published"
assumed: [pitch_diameter_mm, inner_conformity, outer_conformity]
notes:
  - "Low-confidence entry: the ball count and diameter come from a public worked example, not from an NSK datasheet; verify against the bearing before relying on it."
  - "The pitch diameter is the (bore + OD)/2 approximation; for CWRU's 6205 the same approximation is 1.4 % low (38.5 vs 39.04 mm), so expect errors of order 1 % in the fault orders."
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
