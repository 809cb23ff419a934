# 1/4-scale OLAF (Offshore Loading Arm Footless) model of the thesis Sec. 1.4.1: every length is
# the full-scale one divided by 4 (the OLAF and the DCMA share the kinematic structure, Sec.
# 1.4.2). Format and frames: docs/kin.md. Angles in degrees, lengths in metres.
# Values the thesis does not give are marked "chosen" (plausible, documented in docs/kin.md).
type: loading_arm
name: olaf
description: 1/4-scale OLAF model on its hexapod (thesis Sec. 1.4.1)
scale: 0.25
geometry:          # modified DH lengths (docs/kin.md, "Loading-arm DH model")
  r1_m: 2.75       # inboard joint axis above the hexapod deck (chosen: full scale / 4)
  d2_m: 0.25       # inboard joint ahead of the slew axis (chosen)
  r2_m: 0.0        # lateral offset of the inboard joint (chosen)
  d3_m: 2.5        # inboard link (10 m / 4)
  r3_m: 0.15       # lateral offset between the inboard and outboard link planes (chosen)
  d4_m: 2.5        # outboard link (10 m / 4)
  r4_m: 0.0        # lateral offset of the Style 80 joint (chosen)
  d5_m: 0.075       # swivel axis ahead of the Style 80 joint (chosen)
  r5_m: -0.625     # swivel frame 0.625 m below the Style 80 joint (chosen)
  d6_m: 0.0        # lateral offset of the coupler centre (chosen)
  r6_m: 0.3        # coupler face 0.3 m ahead of the swivel axis (chosen)
joints:            # order and names fixed: phi, alpha, beta, theta, gamma
  - name: phi
    description: slew (joint 1)
    range_deg: [-60, 60]             # chosen
    actuated: true
    velocity_max_deg_s: 10.0          # Table 5.5
    acceleration_max_deg_s2: 5.0     # Table 5.5
    jerk_max_deg_s3: 2.0             # Table 5.5
  - name: alpha
    description: inboard (joint 2), elevation of the inboard link
    range_deg: [-10, 95]             # chosen (parking at 90)
    actuated: true
    velocity_max_deg_s: 5.0          # Table 5.5
    acceleration_max_deg_s2: 4.0     # Table 5.5
    jerk_max_deg_s3: 2.0             # Table 5.5
  - name: beta
    description: outboard (joint 3), outboard link from the downward deck normal
    range_deg: [-20, 95]             # chosen (parking at 80)
    actuated: true
    velocity_max_deg_s: 10.0          # Table 5.5
    acceleration_max_deg_s2: 5.0     # Table 5.5
    jerk_max_deg_s3: 5.0             # Table 5.5
  - name: theta
    description: Style 80 inclination from its gravity equilibrium (joint 4, free)
    range_deg: [-30, 30]             # chosen
    actuated: false
  - name: gamma
    description: swivel (joint 5)
    range_deg: [-90, 90]             # chosen
    actuated: true
    velocity_max_deg_s: 5.0          # chosen (not in Table 5.5: joint 5 was not used)
    acceleration_max_deg_s2: 4.0     # chosen
    jerk_max_deg_s3: 2.0             # chosen
alpha_minus_beta_range_deg: [-80, 85]  # counterweight parallelogram (chosen)
parking_deg: {phi: 0, alpha: 90, beta: 80}   # thesis Sec. 1.3.1.1
tolerance:
  position_m: 0.025      # thesis Sec. 2.2.3 (1/4-scaled tolerance 25 mm)
  orientation_deg: 5.0   # angles do not scale (thesis Sec. 1.3.2)
flanging_area:           # box in R_0, in front of the arm (the arm reaches towards -y_0); chosen
  x_m: [-0.75, 0.75]
  y_m: [-3.75, -2.75]
  z_m: [-0.5, 1.0]
  heading_deg: [-15, 15]  # manifold heading range about the vertical
# Inertial data (docs/dyn.md), all chosen: the DCMA's scaled by 1/4 (masses / 64, inertias
# / 1024, lengths / 4), except the Style 80 and the coupler, whose inertias give the period of
# thesis Table 3.4 (1.50 s computed; the OLAF's pendulum is not a scaled DCMA's). The
# counterweights balance the arm exactly. Each body in its frame: mass_kg, com_m [x, y, z],
# inertia_kgm2 [ixx, iyy, izz, ixy, ixz, iyz] about the centre of mass.
links:             # one per DH row, in R_1 .. R_5
  - {name: turntable, mass_kg: 156.25, com_m: [0, 0, -0.2], inertia_kgm2: [8.75, 8.75, 10.99, 0, 0, 0]}
  - {name: inboard, mass_kg: 218.75, com_m: [1.25, 0, 0], inertia_kgm2: [2.46, 113.9, 113.9, 0, 0, 0]}
  - {name: outboard, mass_kg: 140.625, com_m: [1.125, 0, 0], inertia_kgm2: [1.58, 107.4, 107.4, 0, 0, 0]}
  - {name: style80, mass_kg: 46.875, com_m: [-0.125, 0.3, 0], inertia_kgm2: [2.2805, 0.456, 2.2805, 0, 0, 0]}
  - {name: swivel and coupler, mass_kg: 78.125, com_m: [0, 0, 0.125], inertia_kgm2: [2.5, 2.5, 1.0, 0, 0, 0]}
counterweights:
  inboard: {mass_kg: 562.5, com_m: [-1.71875, 0, 0], inertia_kgm2: [14.65, 11.72, 20.5, 0, 0, 0]}      # in R_2
  outboard: {mass_kg: 312.5, com_m: [-1.421875, 0, 0], inertia_kgm2: [7.81, 5.86, 9.77, 0, 0, 0]}     # on the crank
parallelogram:
  crank_length_m: 0.75
  crank: {mass_kg: 23.4375, com_m: [-0.375, 0, 0], inertia_kgm2: [0.186, 1.099, 1.099, 0, 0, 0]}
  rod: {mass_kg: 23.4375, com_m: [1.25, 0, 0], inertia_kgm2: [0.0586, 12.2, 12.2, 0, 0, 0]}
style80_damping_nms_rad: 4.97   # 2 % of critical damping of the swing
