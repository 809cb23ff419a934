# Thesis Sec. 5.3.2.1: the 1/4-scale OLAF connects to a manifold moving in sines (A_y 0.15 m,
# A_z 0.40 m, f_y 0.05 Hz, f_z 0.03 Hz). The DCMA's procedure Froude-scaled to 1/4: lengths / 4,
# times / 2, speeds / 2. The built-in scenario `olaf-sine` is this file. Format: docs/sim.md.
name: olaf-sine
description: OLAF 1/4-scale arm, sine manifold motion (thesis Sec. 5.3.2.1)
arm: olaf
seed: 1
duration_s: 300
controller_period_s: 0.03
motion:
  type: sine
  amplitude_y_m: 0.15
  amplitude_z_m: 0.40
  frequency_y_hz: 0.05
  frequency_z_hz: 0.03
planning:
  planner: predictive
  reference: oracle
  horizon: 8              # the thesis' 4 looks too short a time ahead at T_p = 0.42 s (docs/sim.md)
  steps: 14               # T_p = 14 x 30 ms = 0.42 s
  lambda: 1.0e-4
  terminal_weight: 0.01
  max_iterations: 8
procedure:
  pursuit_distance_m: 0.25
  final_distance_m: 0.0075
  distance_velocity_m_s: 0.025
  distance_acceleration_m_s2: 0.01
  distance_jerk_m_s3: 0.01
  reached_tolerance_m: 0.0125
  reached_hold_s: 1.0
  clamp_tolerance_m: 0.025          # the OLAF's coupler tolerance
  unclamp_time_s: 2.5
  error_warning_m: 0.0125
  error_stop_m: 0.025
  speed_warning_m_s: 0.25
  speed_stop_m_s: 0.5
  clearance_warning_m: 0.075
  clearance_stop_m: 0.025
  # In the reference installation at 1/4 scale the OLAF's arm passes about 0.025 m over the
  # LNGC's rail at its target, within this stop level: the monitor warns only (docs/sim.md).
  clearance_stops: false
  joint_margin_warning_deg: 2.864788975654116  # 0.05 rad
  joint_margin_stop_deg: 1.1459155902616465  # 0.02 rad
  joint_margin_release_deg: 0.5729577951308232  # 0.01 rad
sensors:
  total_station: {rate_hz: 10, latency_s: 0.1, noise_m: 0.001, noise_ppm: 1.5, timeout_s: 0.5, outlier_m: 0.075}
  imu: {rate_hz: 100, latency_s: 0.01, noise_deg: 0.011459155902616465, timeout_s: 0.5, outlier_deg: 17.188733853924695}
operator:
  deploy_at_s: 2
  approach_after_s: 10
  flange_at_heave_zero: true
  clamped_hold_s: 15
  resume_after_stop: false
