# LDK UER204 ball bearing insert: the XJTU-SY run-to-failure test bearing.
name: ldk-uer204
designation: LDK UER204
manufacturer: LDK
type: deep_groove_ball
n_elements: 8
element_diameter_mm: 7.92
pitch_diameter_mm: 34.55
contact_angle_deg: 0.0
source:
  n_elements: "Wang, Lei, Li, Li, 'A hybrid prognostics approach for estimating remaining useful life of rolling element bearings', IEEE Trans. Reliability 69(1) (2020) 401-412, doi:10.1109/TR.2018.2882682 (XJTU-SY data set, https://github.com/WangBiaoXJTU/xjtu-sy-bearing-datasets), bearing parameter table: 8 balls"
  element_diameter_mm: "Wang et al. 2020, XJTU-SY bearing parameters: ball diameter 7.92 mm"
  pitch_diameter_mm: "Wang et al. 2020, XJTU-SY bearing parameters: bearing mean (pitch) diameter 34.55 mm"
  contact_angle_deg: "Wang et al. 2020, XJTU-SY bearing parameters: contact angle 0 deg"
assumed: [inner_conformity, outer_conformity]
notes:
  - "The same Z = 8, 7.92 mm, 34.55 mm, 0 deg tuple is used by public XJTU-SY analysis code (e.g. the MATLAB example at https://blog.csdn.net/DXl__DXl/article/details/138228680)."
  - "Fault orders: BPFO 3.083, BPFI 4.917 (x shaft speed)."
  - "UER204 is an insert (wide inner ring) ball bearing with a 20 mm bore; its ring dimensions and clearance are not given by the cited source, so they are left out."
  - "Groove conformities are not published; 0.52 is assumed (typical deep-groove values 0.515–0.53; Harris & Kotzalas 2007)."
