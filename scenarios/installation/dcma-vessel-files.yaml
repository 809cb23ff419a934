# The thesis' reference sea state with both vessels read from vessel files (docs/sea.md) and
# moored side by side with a 5 m fender gap, same heading. The files hold the arm foot (FLNG)
# and manifold (LNGC) positions that put the manifold at the centre of the DCMA's flanging
# area: this is the installation of dcma-reference-sea, and gives the same run.
# `mla scene check scenarios/installation/dcma-vessel-files.yaml --out DIR` draws it.
name: dcma-vessel-files
description: reference sea state, vessels from vessel files, side-by-side layout, full-scale DCMA
base: dcma-sine
motion:
  type: sea
  hs_m: 2.0
  period_s: 9.0
  period_kind: t1
  direction_deg: 90
  flng: ../../config/vessels/flng-parametric.yaml
  lngc: ../../config/vessels/lngc-parametric.yaml
  layout:
    fender_gap_m: 5.0
    lngc_heading_deg: 0
    lngc_x_offset_m: 0.0
procedure: {clearance_monitor: conservative}   # a sea faster than the joints: act early (docs/sim.md)
