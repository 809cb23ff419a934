// The thesis' study of the joint torques on the moving FLNG deck (P. Besset, thesis Sec. 3.3.3.2,
// Fig. 3.18-3.20): the loading arm follows the manifold in a pursuit scenario (ideal joints,
// q = q_ref), the deck moves with the scenario's sea, the Style 80 swings freely, and the
// actuated joints' torques are split as in eq. 3.8, tau = M qdd + V + G + B (mla::dyn).
//
// How the motion is built:
//  - the actuated joints (phi, alpha, beta, gamma) follow the references of the pursuit's joint
//    drive (q, qd, qdd at every controller period T_e), interpolated within each period by the
//    quintic that matches q, qd and qdd at both ends; or, with `hold_joints`, stay at the first
//    target at rest (the thesis' Fig. 3.18: deployed arm, no joint motion);
//  - the base R_0 moves as the arm foot r_P_0 of the same sea (the scenario's scene and seed, the
//    streaming generator of SeaManifoldMotion), with its exact derivatives, at the exact time of
//    every evaluation; a sine scenario has a level, fixed deck;
//  - the Style 80 (theta_deck, free, damped) is integrated by RK4 (dyn::rk4_free_step) at a
//    whole fraction of T_e, from its gravity equilibrium at rest at the first instant.
//
// What is recorded every T_e, per actuated joint [N m]: tau_M = (M qdd)_k (qdd with the Style 80's
// own acceleration), tau_V, tau_G, tau_B, tau = rnea (checked against the sum), the gravity-only
// torque tau_gravity (gravity in R_0 at the deck's attitude, no base acceleration: the thesis'
// "gravity only"), the inertial torque tau - tau_gravity ("all inertia effects except gravity"),
// and the torque of the joint motions alone (no gravity, base at rest: Fig. 3.19, bottom).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "mla/sim/joint_drive.hpp"
#include "mla/sim/pursuit.hpp"

namespace mla::sim {

struct DynamicsStudyOptions {
  PlannerKind planner = PlannerKind::Predictive;  // of the pursuit (oracle reference)
  bool hold_joints = false;  // the arm held at its first target (Fig. 3.18) instead of pursuing
  // Upper bound of the Style 80's RK4 step [s]; the step is T_e / ceil(T_e / max_step_s).
  double max_step_s = 0.005;
  double gravity_m_s2 = 9.81;
  // Throws std::invalid_argument naming the option: a step outside [1e-5 s, T_e], a gravity
  // outside [0.1, 100] m/s^2, a statistics window (duration - warm-up) under 64 periods.
  void validate(const PursuitScenario& scenario) const;
};

// One actuated joint's torques [N m], one value per recorded instant.
struct JointTorqueSeries {
  std::vector<double> tau_M, tau_V, tau_G, tau_B, tau;
  std::vector<double> tau_gravity;  // gravity alone (G with no base acceleration)
  std::vector<double> tau_joints;   // the joint motions alone (no gravity, base at rest)
  [[nodiscard]] double inertial(std::size_t i) const noexcept { return tau[i] - tau_gravity[i]; }
};

struct DynamicsStudySeries {
  std::vector<double> t;                    // s
  std::array<JointTorqueSeries, 4> joints;  // phi, alpha, beta, gamma
  std::vector<double> theta_deck_rad;       // the Style 80 from the downward deck normal
  std::vector<double> theta_rad;            // the inclinometer (from the gravity equilibrium)
};

// One-sided Welch PSD (Hann, 50 % overlap) of the inertial torques over the statistics window,
// their mean removed, and the amplitude of each bin, sqrt(2 S df) (the amplitude of a sine of
// that bin's power).
struct DynamicsSpectra {
  std::vector<double> frequency_hz;
  std::array<std::vector<double>, 4> psd_nm2_hz;
  std::array<std::vector<double>, 4> amplitude_nm;
};

// Over the statistics window (t >= the scenario's warm-up).
struct JointTorqueSummary {
  double tau_peak_nm = 0.0, tau_rms_nm = 0.0;
  double gravity_peak_nm = 0.0;
  double inertial_peak_nm = 0.0, inertial_rms_nm = 0.0;
  double joints_peak_nm = 0.0;  // the joint motions alone
  // The inertial share: rms(tau - tau_gravity) / rms(tau), and the same with peaks.
  double inertial_share_rms = 0.0, inertial_share_peak = 0.0;
  // The frequency below which 95 % of the inertial torque's spectral energy lies (mean removed).
  double inertial_f95_hz = 0.0;
  // The share of that energy above the arm's first structural mode.
  double inertial_above_mode_fraction = 0.0;
};

struct DynamicsStudyResult {
  PursuitScenario scenario;
  DynamicsStudyOptions options;
  double step_s = 0.0;             // the RK4 step used
  double first_mode_hz = 0.0;      // the arm's first structural mode (thesis Table 3.1)
  DynamicsStudySeries series;
  DynamicsSpectra spectra;
  std::array<JointTorqueSummary, 4> joints;
  double swing_amplitude_deg = 0.0;  // max |theta| of the Style 80 over the window
  double swing_rms_deg = 0.0;
  // The checks done while recording: max |tau - (tau_M + tau_V + tau_G + tau_B)| over every
  // actuated joint and instant, and max |tau_theta + c qd_theta| of the free Style 80 [N m].
  double split_residual_max_nm = 0.0;
  double free_joint_residual_max_nm = 0.0;
  PursuitMetrics pursuit;  // of the pursuit run (empty with hold_joints)
};

// The first measured structural mode of a built-in loading arm [Hz] (thesis Table 3.1: DCMA
// 0.37 Hz, OLAF 2.0 Hz); throws std::invalid_argument for another name.
[[nodiscard]] double first_structural_mode_hz(const std::string& arm);

// Runs the study (deterministic for a given scenario). Throws std::invalid_argument on bad
// options or a scenario whose arm has no inertial data, std::runtime_error when the pursuit or
// the IK of the first target fails, std::logic_error when a recorded split does not sum to the
// Newton-Euler torques (relative 1e-9).
[[nodiscard]] DynamicsStudyResult run_dynamics_study(const PursuitScenario& scenario,
                                                     const DynamicsStudyOptions& options);

// summary.json: the settings, per joint the JointTorqueSummary (names in the keys, with units),
// the Style 80's swing, the checks, the first mode and the thesis' figures beside ours.
[[nodiscard]] std::string dynamics_study_summary_json(const DynamicsStudyResult& result);

// Writes DIR/torques.csv (t_s, then per joint <name>_tau_M_Nm, _tau_V_Nm, _tau_G_Nm, _tau_B_Nm,
// _tau_Nm, _tau_gravity_Nm, _tau_inertial_Nm, _tau_joints_Nm, then theta_deck_deg, theta_deg),
// DIR/spectra.csv (frequency_hz, per joint <name>_psd_Nm2_Hz, <name>_amplitude_Nm),
// DIR/summary.json and the figures DIR/torques.svg (total, gravity only, inertial: Fig. 3.18),
// DIR/joint_motion_torques.svg (total and joint motions only: Fig. 3.19), DIR/spectra.svg
// (Fig. 3.20, with the first mode) and DIR/style80.svg. Returns the paths; throws
// std::runtime_error naming a path it cannot write.
std::vector<std::filesystem::path> write_dynamics_study(const DynamicsStudyResult& result,
                                                        const std::filesystem::path& dir);

// The quintic x(tau) on [0, h] with x, x', x'' equal to (p0, v0, a0) at 0 and (p1, v1, a1) at h,
// evaluated at tau: {x, x', x''}. Exact for any polynomial of degree <= 5.
struct QuinticSample {
  double p, v, a;
};
[[nodiscard]] QuinticSample quintic_hermite(double p0, double v0, double a0, double p1,
                                            double v1, double a1, double h,
                                            double tau) noexcept;

}  // namespace mla::sim
