# The reference sea state Froude-scaled to 1/4 for the OLAF (lengths / 4, times / 2), both
# vessels, with the procedure of olaf-sine. The built-in scenario `olaf-reference-sea` is this
# file. This sea is faster than the OLAF's joint limits allow: the deployment does not end, and
# the chasing coupler would come into the manifold's pipework (seed 1: 0.20 m into it with the
# clearance stops off). The clearance monitor stops the arm and retreats it to park when the
# manifold comes at it. It does not connect. olaf-followable-sea.yaml is a sea the OLAF can
# follow.
name: olaf-reference-sea
description: reference sea state (Hs 2 m, T1 9 s, beam seas) Froude-scaled to 1/4, OLAF
base: olaf-sine
motion: {type: sea, hs_m: 2.0, period_s: 9.0, period_kind: t1, direction_deg: 90, scale: 4, vessels: parametric}
procedure: {clearance_stops: true, clearance_monitor: conservative}   # a sea faster than the joints: act early (docs/sim.md)
