# The NICE bearing of the MFPT (Society for Machinery Failure Prevention Technology) test rig.
name: mfpt-nice
designation: NICE ball bearing (MFPT bearing fault test rig)
manufacturer: NICE
type: deep_groove_ball
n_elements: 8
element_diameter_mm: 5.969        # 0.235 in
pitch_diameter_mm: 31.623         # 1.245 in
contact_angle_deg: 0.0
source:
  n_elements: "MFPT Fault Data Sets README (E. Bechhoefer, NRG Systems): 8 rolling elements; ../shared/data/real/mfpt_outer_vload_1.yaml"
  element_diameter_mm: "MFPT README: roller diameter 0.235 in (mfpt_*.yaml: 5.969 mm)"
  pitch_diameter_mm: "MFPT README: pitch diameter 1.245 in (mfpt_*.yaml: 31.623 mm)"
  contact_angle_deg: "MFPT README: contact angle 0 deg"
  defect_multiples: "mfpt_*.yaml defect_multiples_computed: BPFO 3.24498, BPFI 4.75502, FTF 0.40562, BSF 2.55456"
assumed: [inner_conformity, outer_conformity]
notes:
  - "The MFPT README calls the rolling elements 'rollers' (0.235 in roller diameter), but the NICE test bearing is a ball bearing; it is catalogued as a deep groove ball bearing."
  - "Bore, outer diameter, width and clearance class are not published, so they are left out."
  - "The original .mat files store a cage frequency (14.84 Hz at 25 Hz shaft) that is inconsistent with this geometry (10.14 Hz); use the geometry."
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
