# The smoke campaign (docs/campaign.md): a few OLAF connections, CI runs it through `mla campaign`
# (under 2 minutes on two workers). Hs 0.15 m (full scale, Froude-scaled to the 1/4-scale arm)
# is the sea the OLAF's joints can follow (scenarios/olaf-followable-sea.yaml): it connects; at
# Hs 1 m the joint targets leave Table 5.5's limits and it does not. The procedure is olaf-sine's
# (the clearance monitor's defaults), as in olaf-followable-sea.
name: smoke
description: OLAF, beam sea, two sea states, two seeds, ideal joints
arms:
  olaf:
    base: olaf-sine            # the procedure, sensors and operator of the 1/4-scale arm
    scale: 4                   # the sea Froude-scaled to 1/4
    overrides: {duration_s: 150}
sea: {period_kind: t1, vessels: parametric}
axes:
  hs_m: [0.15, 1.0]
  period_s: [9]
  heading_deg: [90]
  arm: [olaf]
  planner: [predictive]
  reference: [oracle]
  joints: [ideal]
  seeds: [1, 2]
