# Full-scale DCMA (Double Counterweight Marine Arm), thesis Sec. 1.4.2: 10 m riser, links about
# 10 m each, about 100 t. Format and frames: docs/kin.md. Angles in degrees, lengths in metres.
# Values the thesis does not give are marked "chosen" (plausible, documented in docs/kin.md).
type: loading_arm
name: dcma
description: full-scale Double Counterweight Marine Arm on a 10 m riser (thesis Sec. 1.4.2)
scale: 1.0
geometry:          # modified DH lengths (docs/kin.md, "Loading-arm DH model")
  r1_m: 11.0       # inboard joint axis above the deck: 10 m riser (thesis) + 1.0 m link 1 (chosen)
  d2_m: 1.0        # inboard joint ahead of the slew axis (chosen)
  r2_m: 0.0        # lateral offset of the inboard joint (chosen)
  d3_m: 10.0       # inboard link (thesis: "each of its links is 10 meters long")
  r3_m: 0.6        # lateral offset between the inboard and outboard link planes (chosen)
  d4_m: 10.0       # outboard link (thesis)
  r4_m: 0.0        # lateral offset of the Style 80 joint (chosen)
  d5_m: 0.3        # swivel axis ahead of the Style 80 joint (chosen)
  r5_m: -2.5       # swivel frame 2.5 m below the Style 80 joint (chosen)
  d6_m: 0.0        # lateral offset of the coupler centre (chosen)
  r6_m: 1.2        # coupler face 1.2 m ahead of the swivel axis (chosen)
joints:            # order and names fixed: phi, alpha, beta, theta, gamma
  - name: phi
    description: slew (joint 1)
    range_deg: [-60, 60]             # chosen
    actuated: true
    velocity_max_deg_s: 5.0          # Table 5.5
    acceleration_max_deg_s2: 0.3     # Table 5.5
    jerk_max_deg_s3: 0.2             # Table 5.5
  - name: alpha
    description: inboard (joint 2), elevation of the inboard link
    range_deg: [-10, 95]             # chosen (parking at 90)
    actuated: true
    velocity_max_deg_s: 6.0          # Table 5.5
    acceleration_max_deg_s2: 0.4     # Table 5.5
    jerk_max_deg_s3: 0.3             # Table 5.5
  - name: beta
    description: outboard (joint 3), outboard link from the downward deck normal
    range_deg: [-20, 95]             # chosen (parking at 80)
    actuated: true
    velocity_max_deg_s: 8.0          # Table 5.5
    acceleration_max_deg_s2: 0.3     # Table 5.5
    jerk_max_deg_s3: 0.2             # Table 5.5
  - name: theta
    description: Style 80 inclination from its gravity equilibrium (joint 4, free)
    range_deg: [-30, 30]             # chosen
    actuated: false
  - name: gamma
    description: swivel (joint 5)
    range_deg: [-90, 90]             # chosen
    actuated: true
    velocity_max_deg_s: 3.0          # chosen (not in Table 5.5: joint 5 was not used)
    acceleration_max_deg_s2: 0.3     # chosen
    jerk_max_deg_s3: 0.2             # chosen
alpha_minus_beta_range_deg: [-80, 85]  # counterweight parallelogram (chosen)
parking_deg: {phi: 0, alpha: 90, beta: 80}   # thesis Sec. 1.3.1.1
tolerance:
  position_m: 0.10       # thesis Sec. 1.3.2
  orientation_deg: 5.0   # thesis Sec. 1.3.2
flanging_area:           # box in R_0, in front of the arm (the arm reaches towards -y_0); chosen
  x_m: [-3.0, 3.0]
  y_m: [-15.0, -11.0]
  z_m: [-2.0, 4.0]
  heading_deg: [-15, 15]  # manifold heading range about the vertical
# Collision envelope (docs/kin.md, docs/sim.md "Clearance geometry"): the radii of the capsules
# around the links of a 16 in arm (product pipe OD 406 mm), all chosen: they envelope the pipe,
# its swivel joints and the structure carrying it.
collision:
  riser_radius_m: 0.6       # chosen: riser column about 1.2 m across at its base bearing
  inboard_radius_m: 0.45    # chosen: 16 in pipe on the inboard boom with its sheaves
  outboard_radius_m: 0.35   # chosen: 16 in pipe with the outboard arm's structure
  drop_radius_m: 0.3        # chosen: Style 80 swivels and the 16 in drop pipe (about 0.6 m across)
  coupler_radius_m: 0.5     # chosen: coupler with its clamps and release valve, about 1 m across
# Inertial data (docs/dyn.md), all chosen: the thesis gives no masses. About 100 t of moving parts
# with 10 m links; the counterweights balance the arm exactly, as the design intends (the centre
# of mass of everything beyond the inboard joint stays on its axis for every alpha and beta, so
# gravity loads neither cylinder); the Style 80 swings with the period of thesis Table 3.4
# (3.70 s computed) about its gravity equilibrium, which the swivel does not move (the swivel and
# coupler's centre of mass on the swivel axis, as the IK assumes, eq. A.3). Each body in its frame:
# mass_kg, com_m [x, y, z], inertia_kgm2 [ixx, iyy, izz, ixy, ixz, iyz] about the centre of mass.
links:             # one per DH row, in R_1 .. R_5
  - {name: turntable, mass_kg: 10000, com_m: [0, 0, -0.8], inertia_kgm2: [8960, 8960, 11250, 0, 0, 0]}
  - {name: inboard, mass_kg: 14000, com_m: [5.0, 0, 0], inertia_kgm2: [2520, 116700, 116700, 0, 0, 0]}
  - {name: outboard, mass_kg: 9000, com_m: [4.5, 0, 0], inertia_kgm2: [1620, 110000, 110000, 0, 0, 0]}
  - {name: style80, mass_kg: 3000, com_m: [-0.5, 1.2, 0], inertia_kgm2: [8745, 1750, 8745, 0, 0, 0]}
  - {name: swivel and coupler, mass_kg: 5000, com_m: [0, 0, 0.5], inertia_kgm2: [12000, 12000, 4800, 0, 0, 0]}
counterweights:
  inboard: {mass_kg: 36000, com_m: [-6.875, 0, 0], inertia_kgm2: [15000, 12000, 21000, 0, 0, 0]}    # in R_2
  outboard: {mass_kg: 20000, com_m: [-5.6875, 0, 0], inertia_kgm2: [8000, 6000, 10000, 0, 0, 0]}   # on the crank
parallelogram:
  crank_length_m: 3.0
  crank: {mass_kg: 1500, com_m: [-1.5, 0, 0], inertia_kgm2: [190, 1125, 1125, 0, 0, 0]}
  rod: {mass_kg: 1500, com_m: [5.0, 0, 0], inertia_kgm2: [60, 12500, 12500, 0, 0, 0]}
style80_damping_nms_rad: 3140   # 2 % of critical damping of the swing
# Hydraulic actuation of phi, alpha, beta and their controllers (docs/joint.md). The thesis
# gives the pump (Sec. 1.4.2), the delays (Table 3.2: below 0.10 s), the bandwidths (Table
# 3.3), the modes (Table 3.1), the controller period and derivative (Sec. 5.3.1) and the gains
# (Table 5.4); the gain curves have the shape of Fig. 3.10 with chosen values; which mode of
# Table 3.1 sits on which joint is chosen.
hydraulics:
  pump_flow_l_min: 100         # Sec. 1.4.2 (300 bar, 100 L/min pump)
  supply_pressure_bar: 300     # Sec. 1.4.2
  controller_period_s: 0.03    # Sec. 5.3.1 (T_e, PLC)
  derivative_samples: 16       # Sec. 5.3.1 (N_d)
  joints:
    phi:
      dead_zone: [-0.03, 0.02]     # chosen (Fig. 3.10: dead zone and offset)
      gain_curve_deg_s: [[-1, -40], [-0.15, -8], [-0.06, -2.4], [0.06, 2.6], [0.15, 8.5], [1, 42]]  # chosen
      valve_order: 1               # chosen (no oscillation of the full-scale cylinders, Fig. 3.9)
      bandwidth_hz: 0.25           # Table 3.3
      delay_s: 0.08                # chosen (Table 3.2: below 0.10 s)
      cylinder: {bore_m: 0.125, rod_m: 0.07, lever_m: 0.6}   # chosen
      mode: {frequency_hz: 0.37, damping_ratio: 0.02}         # Table 3.1; damping chosen
      encoder: {resolution_deg: 0.01, noise_deg: 0.005}       # chosen
      gains: {kp: 6.05, ki: 0.0, kd: 0.0, kv: 1.0, ka: 0.0, kq: 0.0}  # tuned on the model by the thesis' procedure (Sec. 5.3.1, docs/joint.md):
                                   # Ziegler-Nichols P of Ku 12.106 (Table 5.4's terms).
                                   # Table 5.4: {kp: 1.25, ki: 0.0, kd: 0.0, kv: 1.0, ka: 0.0, kq: 0.0}
    alpha:
      dead_zone: [-0.02, 0.035]    # chosen
      gain_curve_deg_s: [[-1, -45], [-0.15, -9.5], [-0.07, -3.2], [0.07, 2.6], [0.15, 9], [1, 46]]  # chosen
      valve_order: 1               # chosen
      bandwidth_hz: 0.54           # Table 3.3
      delay_s: 0.08                # chosen (Table 3.2: below 0.10 s)
      cylinder: {bore_m: 0.125, rod_m: 0.07, lever_m: 0.6}   # chosen
      mode: {frequency_hz: 0.56, damping_ratio: 0.02}         # Table 3.1; damping chosen
      encoder: {resolution_deg: 0.01, noise_deg: 0.005}       # chosen
      gains: {kp: 5.92, ki: 0.0, kd: 0.0, kv: 1.0, ka: 0.0, kq: 0.0}  # tuned on the model by the thesis' procedure (Sec. 5.3.1, docs/joint.md):
                                   # Ziegler-Nichols P of Ku 11.834 (Table 5.4's terms).
                                   # Table 5.4: {kp: 1.8, ki: 0.0, kd: 0.0, kv: 1.0, ka: 0.0, kq: 0.0}
    beta:
      dead_zone: [-0.025, 0.025]   # chosen
      gain_curve_deg_s: [[-1, -60], [-0.15, -12], [-0.06, -3.8], [0.06, 4], [0.15, 12.5], [1, 62]]  # chosen
      valve_order: 1               # chosen
      bandwidth_hz: 0.25           # Table 3.3
      delay_s: 0.08                # chosen (Table 3.2: below 0.10 s)
      cylinder: {bore_m: 0.125, rod_m: 0.07, lever_m: 0.6}   # chosen
      mode: {frequency_hz: 3.69, damping_ratio: 0.02}         # Table 3.1; damping chosen
      encoder: {resolution_deg: 0.01, noise_deg: 0.005}       # chosen
      gains: {kp: 6.05, ki: 0.0, kd: 0.0, kv: 1.0, ka: 0.0, kq: 0.0}  # tuned on the model by the thesis' procedure (Sec. 5.3.1, docs/joint.md):
                                   # Ziegler-Nichols P of Ku 12.092 (Table 5.4's terms).
                                   # Table 5.4: {kp: 4.4, ki: 0.0, kd: 0.0, kv: 1.0, ka: 0.0, kq: 0.0}
calibration:
  source: "cli test"
  dh_deviation:
    - {alpha_deg: 0.1, d_m: 0.002, theta_deg: -0.2, r_m: 0.003, beta_deg: 0}
    - {alpha_deg: -0.2, d_m: 0.004, theta_deg: 0.3, r_m: -0.001, beta_deg: 0.15}
    - {alpha_deg: 0.05, d_m: -0.01, theta_deg: 0.1, r_m: 0.002, beta_deg: -0.2}
    - {alpha_deg: 0.3, d_m: 0.005, theta_deg: -0.1, r_m: 0.004, beta_deg: 0.1}
    - {alpha_deg: -0.1, d_m: 0.001, theta_deg: 0.2, r_m: -0.003, beta_deg: 0}
  tool_deviation: {xyz_m: [0.001, -0.002, 0.003], rpy_deg: [0.1, 0.2, -0.3]}
  base_frame: {xyz_m: [10, 20, 1], rpy_deg: [0, 0, 90]}
  compliance_rad_per_Nm: [0, 1e-7, 2e-7, 0, 0]
