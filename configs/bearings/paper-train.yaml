# The seed paper's high-speed-train bearing (Guo et al. 2025, Machines 13:1117), with assumed pitch geometry.
name: paper-train
designation: "high-speed train bearing of Guo et al. 2025 (type designation not given)"
type: cylindrical_roller
n_elements: 14
element_diameter_mm: 32.0
pitch_diameter_mm: 190.0          # ASSUMED: not given by the paper
contact_angle_deg: 0.0            # ASSUMED (cylindrical roller)
bore_mm: 130.0                    # ASSUMED
outer_diameter_mm: 250.0
clearance_classes:                # ISO 5753-1, cylindrical roller bearings, cylindrical bore, over 120 incl. 140 mm (µm)
  C2: [15, 60]
  CN: [60, 105]
  C3: [100, 145]
  C4: [145, 190]
  C5: [200, 245]
source:
  n_elements: "Guo et al. 2025, Machines 13:1117, §4.1 (../shared/docs/seed-paper-guo-2025.txt): '14 rolling elements'"
  element_diameter_mm: "Guo et al. 2025 §4.1: 'a rolling element diameter of 32 mm'"
  outer_diameter_mm: "Guo et al. 2025 §4.1: 'an outer ring diameter of 250 mm'"
  type: "Guo et al. 2025 §2 speaks of a 'single-row roller bearing' and roller-raceway contact; cylindrical roller assumed (docs/paper-notes.md §2.5)"
  pitch_diameter_mm: "ASSUMED: 190 mm, a plausible axlebox pitch for bore ~130 mm, OD 250 mm; the paper gives none"
  bore_mm: "ASSUMED: ~130 mm"
  contact_angle_deg: "ASSUMED: 0 deg for a cylindrical roller bearing"
  clearance_classes: "ISO 5753-1 cylindrical roller bearings with cylindrical bore, over 120 incl. 140 mm: C2 15-60, CN 60-105, C3 100-145, C4 145-190, C5 200-245 um (https://original-bearing.com/article/s103/radial-internal-clearance-of-cylindrical-roller-bearings-with-a-cylindrical-bore.html); bore range follows from the assumed bore"
assumed: [pitch_diameter_mm, bore_mm, contact_angle_deg, type, clearance_classes]
notes:
  - "Given by the paper: 14 rolling elements, 32 mm element diameter, 250 mm outer diameter. Everything else is assumed."
  - "ERRATUM: the paper's own BPFO values (123.44 Hz at 1200 rpm, 235.79 Hz at 2300 rpm) imply d_m/cos(alpha) = 270.5 mm and 263.9 mm, larger than the 250 mm outer diameter, and not speed-independent (docs/paper-notes.md §2.5). They cannot be reproduced by any real geometry; do not tune this entry to them."
  - "With d_m = 190 mm and alpha = 0 the classical BPFO is 116.4 Hz at 1200 rpm and 223.1 Hz at 2300 rpm (Harris & Kotzalas 2007, Ch. 2 kinematics)."
  - "The paper's clearances of 0.2 / 0.5 um are physically meaningless; ISO 5753-1 CN for this size is 60-105 um."
  - "Roller length and width are not given, so they are left out."
