// The automatic connection, closed loop (thesis Fig. 5.21, Sec. 5.3): sea -> sensors (total
// station for the manifold pose, IMU for the FLNG attitude, with rates, noise, latency and
// injected faults; mla/sim/sensors.hpp) -> watchdogs -> reference over the horizon -> IK ->
// the joint drive (planning and trajectory generator; mla/sim/joint_drive.hpp) -> joints
// (hydraulic with their controllers, or ideal: mla/sim/joint_model.hpp) -> coupler, at the
// 30 ms PLC cycle, with the connection procedure (mla::connect) choosing the target and the
// mode. The procedure sees the joints through their encoders; the coupler's true position
// comes from the joints' true angles. A joint whose true angle leaves its reference by more
// than kFollowingErrorLimitRad is a drive fault (the procedure stops the arm).
// Deterministic for a scenario and its seed.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mla/connect/procedure.hpp"
#include "mla/sim/joint_drive.hpp"
#include "mla/sim/clearance.hpp"
#include "mla/sim/joint_model.hpp"
#include "mla/sim/manifold_motion.hpp"
#include "mla/sim/pose_prediction.hpp"
#include "mla/sim/pursuit.hpp"
#include "mla/sim/sensors.hpp"

namespace mla::sim {

// The operator (or the supervisor) issuing the commands.
struct OperatorScript {
  // false: nobody presses the deck's buttons (the operator's screen drives; the injected
  // emergency stops still fire).
  bool scripted = true;
  double deploy_at_s = 2.0;           // Deploy
  double approach_after_s = 10.0;     // Approach, this long after pursuit starts
  bool flange_at_heave_zero = true;   // Flange when ready and the manifold heave velocity
                                      // crosses zero (Sec. 5.3.2.2); else as soon as ready
  double clamped_hold_s = 20.0;       // Disconnect this long after the clamp (< 0: never)
  bool park_after = true;             // returning to park after the disconnection
  bool resume_after_stop = false;     // Resume this long after a stop: resume_delay_s
  double resume_delay_s = 5.0;
};

struct ConnectionScenario {
  std::string name;
  std::string description;
  std::string arm = "dcma";  // the arm's name (outputs): a built-in arm, or the arm file's name
  // The loading arm read from the scenario's `arm_file` (null: the built-in arm named `arm`).
  std::shared_ptr<const kin::ArmModel> arm_file_model;
  std::uint64_t seed = 1;
  std::shared_ptr<const ManifoldMotion> motion;
  double duration_s = 300.0;  // maximum simulated time; the run ends earlier when parked again
  double controller_period_s = 0.03;
  PlannerKind planner_kind = PlannerKind::Predictive;
  HorizonReference reference = HorizonReference::Oracle;
  // For HorizonReference::Predicted: a model file (`mla predict train`; its T_n and the manifold
  // position it was trained on must fit the arm's scale and flanging area), or else a
  // predictor of this kind (persistence, linear, linear-dof, ann1, ann6) trained on the
  // scenario's own motion (docs/sim.md), at T_n = 0.8 s Froude-scaled.
  std::string predictor_model;
  std::string predictor_kind = "linear";
  std::shared_ptr<const sea::Scene> scene;  // the sea scene behind `motion` (null: sine)
  // The joints the references drive (file: `joints`): the hydraulic joints with the thesis'
  // controllers, or ideal (q = q_ref). Their encoders' noise is seeded by seed + 2000.
  JointKind joints = JointKind::Hydraulic;
  // The deployment from the parking pose (file: `deployment`): along the safe path (down in
  // front of the manifold, never over it; the return the same way back), or direct (every
  // joint time-optimally toward the moving target: its path may swing out over the manifold).
  enum class Deployment { SafePath, Direct } deployment = Deployment::SafePath;
  // The predictive planner of each joint; planner.planning_period_s is T_p, a whole number of
  // controller periods (file: planning.steps x controller_period_s).
  plan::PlannerOptions planner = default_planner();
  connect::ProcedureOptions procedure;
  SensorSpec total_station;
  SensorSpec imu{.rate_hz = 100.0, .latency_s = 0.01, .noise_m = 0.0, .noise_ppm = 0.0,
                 .noise_rad = 2.0e-4, .timeout_s = 0.5, .outlier_m = 0.3};
  OperatorScript operator_script;
  std::vector<Fault> faults;
  // Refuses, naming the field, its value and the reason (std::invalid_argument): bad numbers,
  // a planning period that is not a whole number of controller periods, faults without a
  // valid trigger or duration, a manifold outside the arm's flanging area (a motion made for
  // another arm), an initial target the arm cannot reach.
  void validate() const;
  // The arm the scenario runs: arm_file_model, else the built-in arm `arm` (throws
  // std::invalid_argument for an unknown name).
  [[nodiscard]] kin::ArmModel arm_model() const;
  // T_p in controller periods.
  [[nodiscard]] int planning_steps() const noexcept;
  static plan::PlannerOptions default_planner() {
    plan::PlannerOptions o = simulation_planner_options(10);
    o.planning_period_s = 27 * 0.03;
    return o;
  }
};

// Per-phase statistics.
struct PhaseStats {
  double duration_s = 0.0;
  // The smallest true clearance between the arm and what it must not touch in the phase [m]
  // (+inf: not monitored; ClearanceStats says where the run's smallest was).
  double clearance_min_m = std::numeric_limits<double>::infinity();
  double error_max_m = 0.0;  // true coupler-target error
  double error_rms_m = 0.0;
  long alarms = 0;           // cycles with an alarm (any cause) at warning level or above
  long stops = 0;            // entries into stopping from this phase
  long fallbacks = 0;        // planner fallbacks during the phase
  long samples = 0;
};

// The alarms of one cause (connect::AlarmCause) over a run.
struct AlarmStats {
  long cycles = 0;   // cycles with the cause at warning level or above
  long events = 0;   // times it was raised (a rise of its level, or again after 1 s without)
  connect::Alarm worst = connect::Alarm::None;
  // The value and the threshold the first time the worst level was reached (the cause's unit:
  // m, m/s, rad, s; for a sensor, its connect::SensorStatus).
  double value = 0.0, threshold = 0.0;
};

// The joint monitor's following-error limit |q - q_ref| [rad] (chosen: 2 deg, ten times the
// thesis' 0.2 deg accuracy of the joint controllers, Sec. 5.3.1).
inline constexpr double kFollowingErrorLimitRad = 2.0 * 3.14159265358979323846 / 180.0;
// When the joints count as at rest for the procedure: the drive's references exactly at rest
// and every encoder's speed within kRestSpeedRadS; at the parking pose: also the references on
// it and every encoder within kRestPositionRad of it (chosen: the hydraulic joints settle
// within a few tenths of a degree and creep in the valves' dead zones).
inline constexpr double kRestSpeedRadS = 0.25 * 3.14159265358979323846 / 180.0;
inline constexpr double kRestPositionRad = 0.5 * 3.14159265358979323846 / 180.0;

// Where the smallest clearance of a run occurred (the true poses; clearance.hpp).
struct ClearanceStats {
  bool monitored = false;  // false: the arm file has no collision geometry
  double minimum_m = std::numeric_limits<double>::infinity();
  double t_s = 0.0;
  connect::Phase phase = connect::Phase::Parked;
  ArmPart part = ArmPart::Riser;
  std::string obstacle;  // an Obstacle name; for the coupler "manifold_flange" or "manifold_no_go"
  Eigen::Vector3d arm_point_0_m = Eigen::Vector3d::Zero();       // R_0 [m]
  Eigen::Vector3d obstacle_point_0_m = Eigen::Vector3d::Zero();  // R_0 [m]
  std::size_t sample = 0;  // index into the series
  // The deepest the coupler went into the no-go volume outside approach .. disconnecting [m].
  double coupler_no_go_depth_max_m = 0.0;
};

struct ConnectionMetrics {
  bool connected = false;
  ClearanceStats clearance;
  JointKind joints = JointKind::Hydraulic;
  // The deployment from the parking pose (file: `deployment`): along the safe path (down in
  // front of the manifold, never over it; the return the same way back), or direct (every
  // joint time-optimally toward the moving target: its path may swing out over the manifold).
  enum class Deployment { SafePath, Direct } deployment = Deployment::SafePath;
  // max |q - q_ref| of each joint's true angle over the driven cycles (not while clamped, when
  // the arm follows the manifold passively) [rad]; phi, alpha, beta, gamma.
  std::array<double, 4> joint_tracking_err_max_rad{};
  long following_error_stops = 0;  // drive faults raised by the following-error monitor
  // The true coupler-manifold distance at the clamp; none when never clamped.
  std::optional<double> coupler_error_at_clamp_m;
  // The largest true coupler-target error during pursuit and approach; none when the run
  // never reached pursuit (undefined_reasons says why).
  std::optional<double> pursuit_error_max_m;
  // Why a metric is not defined, by its name (e.g. "pursuit_error_max_m").
  std::map<std::string, std::string> undefined_reasons;
  double tolerance_m = 0.0;
  long limit_violations = 0;
  long generator_failures = 0;  // trajectory-generator failures (each ends in a stop)
  long stops = 0;
  long refused_commands = 0;
  long ik_failures = 0;
  long fallbacks = 0;
  long outliers_rejected = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  std::string final_phase;
  std::array<PhaseStats, connect::kPhaseCount> phases{};
  std::array<AlarmStats, connect::kAlarmCauseCount> alarms{};  // indexed by connect::AlarmCause
};

struct ConnectionEvent {
  double t_s;
  // Phase change, command, fault, generator failure, or alarm: "alarm <level> <cause>:
  // value V threshold T [unit]" (e.g. "alarm stop coupler_error: 0.104 m >= 0.100 m").
  std::string what;
};

struct ConnectionSeries {
  std::vector<double> t, target_distance_m, coupler_error_m, manifold_distance_m;
  std::vector<int> phase, alarm;  // connect::Phase, connect::Alarm (the cycle's worst level)
  std::vector<int> alarm_cause;   // connect::AlarmCause of `alarm`, -1 when none
  std::vector<double> clearance_m;  // the true clearance of the phase's pairs (+inf: none)
  // The controller's clearance on its estimates, its stop distance and its closing distance
  // (ControllerStatus).
  std::vector<double> clearance_estimate_m, clearance_stop_distance_m, clearance_closing_m;
  // The joints' targets (IK), the drive's references (in freewheel, when the arm follows the
  // manifold passively, the passive angles), and the true angles [rad].
  std::array<std::vector<double>, 4> q_target, q_ref, q;
  std::vector<std::array<double, 3>> coupler_p0, manifold_p0;
  // The manifold's orientation in R_0 and the FLNG's attitude (R_0 in R_r), roll, pitch, yaw
  // [rad] (kin::rpy_from_rotation's convention): with the angles, the whole scene of a cycle.
  std::vector<std::array<double, 3>> manifold_rpy, flng_rpy;
  // The controller's sensor health (connect::SensorStatus, indexed by connect::Sensor; -1:
  // unknown, where the controller's status came through the PLC's registers).
  std::array<std::vector<int>, 3> sensor_status;
};

struct ConnectionResult {
  ConnectionScenario scenario;
  ConnectionMetrics metrics;
  ConnectionSeries series;
  std::vector<ConnectionEvent> events;
};

// Progress callback: simulated time, total; called about every simulated second.
using ProgressCallback = std::function<void(double t_s, double total_s)>;

[[nodiscard]] ConnectionResult run_connection(const ConnectionScenario& scenario,
                                              const ProgressCallback& progress = {});

// Where the arm's surroundings are for the clearance monitor: the scene's hulls and layout at
// its scale, or the reference installation at the arm's scale for a sine motion.
[[nodiscard]] InstallationGeometry scenario_installation(const ConnectionScenario& scenario,
                                                         const kin::ArmModel& arm);

// The prediction of a scenario with HorizonReference::Predicted (loads or trains its predictor;
// a loaded model is checked with check_model_for_arm).
[[nodiscard]] std::unique_ptr<PosePrediction> make_scenario_prediction(
    const ConnectionScenario& scenario);

}  // namespace mla::sim

namespace mla::sim {

// The built-in connection scenarios: the files scenarios/NAME.yaml, built into the library and
// read by the scenario file parser (scenario_file.hpp), with `seed` for the sea and the sensor
// noise: "dcma-sine" (Sec. 5.3.2.2: the full-scale arm, sine manifold motion A_y 0.4 m,
// A_z 1.0 m, f_y 0.025 Hz, f_z 0.033 Hz, connection at d_p = 30 mm), "olaf-sine" (Sec. 5.3.2.1,
// 1/4 scale), "dcma-reference-sea" and "olaf-reference-sea" (the reference sea state), the
// other shipped files, and "default" (= dcma-sine), which `mla run` uses with no argument.
// Throws std::invalid_argument listing the names.
[[nodiscard]] ConnectionScenario builtin_connection_scenario(const std::string& name,
                                                            std::uint64_t seed = 1);
[[nodiscard]] std::vector<std::string> builtin_connection_scenario_names();

}  // namespace mla::sim
