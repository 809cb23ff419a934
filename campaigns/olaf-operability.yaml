# The operability study of the 1/4-scale OLAF (Froude: lengths / 4, times / 2) (docs/campaign.md): in which sea states (Hs, Tp, heading)
# does the automatic connection succeed, and how long does it take? Sea states at full scale
# (the reference vessels, parametric RAOs), Froude-scaled to the arm; headings 0-180 deg in
# 30 deg steps (90: beam sea from the LNGC's side), Hs 0.25-3 m, Tp 6-14 s, 5 seeds per cell,
# the predictive planner with the oracle and the predicted (linear) reference, the hydraulic
# joints. 7 x 12 x 9 x 2 x 5 = 7560 connections.
#   mla campaign run --matrix campaigns/olaf-operability.yaml --out results/olaf-operability
#   mla campaign operability results/olaf-operability
name: olaf-operability
description: olaf operability envelope, predictive planner, oracle and predicted reference, hydraulic joints
arms:
  olaf:
    base: olaf-sine
    scale: 4
sea: {period_kind: tp, vessels: parametric}
axes:
  hs_m: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0]
  period_s: [6, 7, 8, 9, 10, 11, 12, 13, 14]
  heading_deg: [0, 30, 60, 90, 120, 150, 180]
  arm: [olaf]
  planner: [predictive]
  reference: [oracle, predicted]
  joints: [hydraulic]
  seeds: [1, 2, 3, 4, 5]
