# The thesis' reference sea state (Table 3.5: Hs 2.0 m, mean period T1 9.0 s, beam seas),
# both vessels, full-scale DCMA, with the procedure of dcma-sine. The built-in scenario
# `dcma-reference-sea` is this file. The relative manifold motion of this sea is faster than
# the DCMA's joint limits (Table 5.5) allow (docs/results.md): the coupler never holds within
# the reached tolerance of its target, so the deployment does not end, and the chasing coupler
# comes at the manifold's pipework (without clearance stops: 0.89 m into it at 92 s). The
# clearance monitor stops the arm at 45.0 s, 4.0 m clear, and retreats it to park when the
# manifold comes at it (seed 1: smallest clearance 1.36 m). No connection.
name: dcma-reference-sea
description: reference sea state (Hs 2 m, T1 9 s, beam seas), both vessels, full-scale DCMA
base: dcma-sine
motion: {type: sea, hs_m: 2.0, period_s: 9.0, period_kind: t1, direction_deg: 90, vessels: parametric}
procedure: {clearance_monitor: conservative}   # a sea faster than the joints: act early (docs/sim.md)
