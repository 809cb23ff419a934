# A first look at the operability envelopes of both arms (docs/campaign.md): a coarse grid of
# the study matrices (olaf-operability.yaml, dcma-operability.yaml), beam and head seas, the
# oracle and the predicted reference, the hydraulic joints, 3 seeds per cell.
# 2 x 2 x 5 x 5 x 2 x 3 = 600 connections (about half an hour on two busy cores).
name: envelopes-quick
description: OLAF and DCMA, beam and head seas, oracle and predicted reference, hydraulic joints, coarse grid
arms:
  olaf: {base: olaf-sine, scale: 4}
  dcma: {base: dcma-sine, scale: 1}
sea: {period_kind: tp, vessels: parametric}
axes:
  hs_m: [0.25, 0.5, 1.0, 2.0, 3.0]
  period_s: [6, 8, 10, 12, 14]
  heading_deg: [0, 90]
  arm: [olaf, dcma]
  planner: [predictive]
  reference: [oracle, predicted]
  joints: [hydraulic]
  seeds: [1, 2, 3]
