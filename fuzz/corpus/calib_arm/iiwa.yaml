# KUKA LBR iiwa 14 R820, 7 axes (thesis Sec. 2.2.2), nominal modified DH parameters
# (DESIGN.md section 6; thesis Table 2.1 keeps KUKA's joint signs). Format: docs/kin.md.
# Angles in degrees, lengths in metres.
type: serial
name: iiwa
description: KUKA LBR iiwa 14 R820 (7 axes), nominal modified DH model
dh:    # X_{j-1,j} = Rx(alpha) Tx(d) Rz(q + theta_offset) Tz(r)
  - {alpha_deg: 0,   d_m: 0.0, theta_offset_deg: 0, r_m: 0.360}
  - {alpha_deg: -90, d_m: 0.0, theta_offset_deg: 0, r_m: 0.0}
  - {alpha_deg: 90,  d_m: 0.0, theta_offset_deg: 0, r_m: 0.420}
  - {alpha_deg: 90,  d_m: 0.0, theta_offset_deg: 0, r_m: 0.0}
  - {alpha_deg: -90, d_m: 0.0, theta_offset_deg: 0, r_m: 0.400}
  - {alpha_deg: -90, d_m: 0.0, theta_offset_deg: 0, r_m: 0.0}
  - {alpha_deg: 90,  d_m: 0.0, theta_offset_deg: 0, r_m: 0.0}
flange_m: 0.126   # flange along z_7
joints:  # ranges and velocities: KUKA data sheet (DESIGN.md 6); accelerations and jerks chosen
  - {name: a1, range_deg: [-170, 170], velocity_max_deg_s: 85,  acceleration_max_deg_s2: 300, jerk_max_deg_s3: 3000}
  - {name: a2, range_deg: [-120, 120], velocity_max_deg_s: 85,  acceleration_max_deg_s2: 300, jerk_max_deg_s3: 3000}
  - {name: a3, range_deg: [-170, 170], velocity_max_deg_s: 100, acceleration_max_deg_s2: 300, jerk_max_deg_s3: 3000}
  - {name: a4, range_deg: [-120, 120], velocity_max_deg_s: 75,  acceleration_max_deg_s2: 300, jerk_max_deg_s3: 3000}
  - {name: a5, range_deg: [-170, 170], velocity_max_deg_s: 130, acceleration_max_deg_s2: 300, jerk_max_deg_s3: 3000}
  - {name: a6, range_deg: [-120, 120], velocity_max_deg_s: 135, acceleration_max_deg_s2: 300, jerk_max_deg_s3: 3000}
  - {name: a7, range_deg: [-175, 175], velocity_max_deg_s: 135, acceleration_max_deg_s2: 300, jerk_max_deg_s3: 3000}
home_deg: [0, 30, 0, -60, 0, 60, 0]   # initial configuration of the IK when none is given (chosen)
# Inertial data (docs/dyn.md), chosen: KUKA publishes none. The masses and principal moments are
# those of the community description of the LBR iiwa 14 R820 (ROS-Industrial URDF), placed in the
# frames of this DH model along each link's segment. Each body in its frame R_j: mass_kg, com_m
# [x, y, z], inertia_kgm2 [ixx, iyy, izz, ixy, ixz, iyz] about the centre of mass.
links:
  - {mass_kg: 4.0, com_m: [0, 0.03, -0.08], inertia_kgm2: [0.1, 0.09, 0.02, 0, 0, 0]}
  - {mass_kg: 4.0, com_m: [0, -0.07, 0.03], inertia_kgm2: [0.05, 0.018, 0.044, 0, 0, 0]}
  - {mass_kg: 3.0, com_m: [0, 0.03, -0.13], inertia_kgm2: [0.08, 0.075, 0.01, 0, 0, 0]}
  - {mass_kg: 2.7, com_m: [0, 0.07, 0.03], inertia_kgm2: [0.03, 0.01, 0.029, 0, 0, 0]}
  - {mass_kg: 1.7, com_m: [0, 0.02, -0.1], inertia_kgm2: [0.02, 0.018, 0.005, 0, 0, 0]}
  - {mass_kg: 1.8, com_m: [0, -0.002, 0.0], inertia_kgm2: [0.005, 0.0036, 0.0047, 0, 0, 0]}
  - {mass_kg: 0.3, com_m: [0, 0, 0.07], inertia_kgm2: [0.001, 0.001, 0.001, 0, 0, 0]}
calibration:
  source: "iiwa \"campaign\" 2017"
  dh_deviation:
    - {alpha_deg: 0.01, d_m: 0.0002, theta_deg: -0.02, r_m: 0.0003, beta_deg: 0}
    - {alpha_deg: -0.02, d_m: 0.0004, theta_deg: 0.03, r_m: -0.0001, beta_deg: 0}
    - {alpha_deg: 0.005, d_m: -0.001, theta_deg: 0.01, r_m: 0.0002, beta_deg: 0}
    - {alpha_deg: 0.03, d_m: 0.0005, theta_deg: -0.01, r_m: 0.0004, beta_deg: 0}
    - {alpha_deg: -0.01, d_m: 0.0001, theta_deg: 0.02, r_m: -0.0003, beta_deg: 0}
    - {alpha_deg: 0.02, d_m: 0.0003, theta_deg: -0.03, r_m: 0.0001, beta_deg: 0}
    - {alpha_deg: 0, d_m: 0, theta_deg: 0.01, r_m: 0.0002, beta_deg: 0}
  tool_deviation: {xyz_m: [0.0001, -0.0002, 0.0003], rpy_deg: [0.01, 0.02, -0.03]}
  base_frame: {xyz_m: [1.5, -2.25, 0.75], rpy_deg: [180, -90, 45]}
  compliance_rad_per_Nm: [0, 1.2e-6, 8e-7, 5e-7, 3e-7, 2e-7, 0]
