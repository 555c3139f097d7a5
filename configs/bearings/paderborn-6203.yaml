# Type 6203 deep groove ball bearing of the Paderborn University (KAt) bearing data set.
name: paderborn-6203
designation: "6203 (FAG, Paderborn KAt bearing data centre)"
manufacturer: FAG (Schaeffler)
type: deep_groove_ball
n_elements: 8
element_diameter_mm: 6.75
pitch_diameter_mm: 28.55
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
  n_elements: "Lessmeier, Kimotho, Zimmer, Sextro, PHM Society European Conference 2016 (doi:10.36001/phme.2016.v3i1.1577), Table 1: 8 rolling elements"
  element_diameter_mm: "Lessmeier et al. 2016, Table 1: rolling element diameter 6.75 mm"
  pitch_diameter_mm: "Lessmeier et al. 2016, Table 1: pitch circle diameter 28.55 mm"
  contact_angle_deg: "Lessmeier et al. 2016, Table 1: nominal pressure angle 0 deg"
  bore_mm: "ISO 15 boundary dimensions of a 6203: d = 17 mm, D = 40 mm, B = 12 mm (e.g. https://designparams.com/parts/bearings/deep-groove/)"
  outer_diameter_mm: "ISO 15 boundary dimensions of a 6203: D = 40 mm"
  width_mm: "ISO 15 boundary dimensions of a 6203: B = 12 mm"
  clearance_classes: "ISO 5753-1 deep groove ball bearings, bore over 10 incl. 18 mm (http://en.shjfbearing.com/news/eventsPage/2525, https://www.ktaiballbearing.com/bearing-technical-info/internal-clearance/)"
assumed: [inner_conformity, outer_conformity]
notes:
  - "Fault orders from this geometry: BPFO 3.054, BPFI 4.946, BSF 1.997, FTF 0.382 (x shaft speed)."
  - "Public analyses of the per-specimen fact sheets report a pitch diameter of 29.05 mm for the non-FAG (MTK/IBU) specimens; that is not verified here. For those specimens, check the fact sheet and override pitch_diameter_mm (BPFO changes by about 0.5 %)."
  - "Not the same geometry as the CWRU fan-end SKF 6203 (skf-6203: 6.746 / 28.499 mm): a designation is not a geometry."
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
