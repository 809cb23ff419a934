#include "mla/sim/connection_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mla/connect/alarm_text.hpp"
#include "mla/kin/arm_file.hpp"
#include "mla/sea/pose.hpp"

namespace mla::sim {

using connect::describe_alarm;
using connect::three_digits;

// The state of the controller and its steps, in the order of a PLC cycle (measure, decide,
// drive).
class ConnectionController::Impl {
 public:
  Impl(const ConnectionScenario& sc, const ManifoldMotion* oracle,
       const PoseVector& manifold_at_start);
  ControllerCycle cycle(const ControllerInput& input);
  void start_from(const std::array<double, 4>& encoders);

  ControllerLog log_;
  Eigen::Vector3d coupler_prev_;
  SensorEstimates estimates_;
  connect::Phase phase_ = connect::Phase::Parked;
  double phase_since_ = 0.0;

 private:
  void measure(const ControllerInput& input);
  connect::CycleInput procedure_input(const ControllerInput& input, const Eigen::Isometry3d& X_t_est,
                                      const Eigen::Isometry3d& X_m_est,
                                      const kin::FlngAttitude& att_est);
  void log(double t, const connect::CycleInput& in, const connect::CycleOutput& out);
  JointCommand drive(long k, double t, const connect::CycleOutput& out,
                     const Eigen::Isometry3d& X_t_est, const kin::FlngAttitude& att_est);
  void follow_target(long k, double t, const Eigen::Isometry3d& X_t_est,
                     const kin::FlngAttitude& att_est);
  void fill_horizon_reference(double t, const kin::FlngAttitude& att_est);
  void deploy_toward(const Eigen::Isometry3d& X_t_est, const kin::FlngAttitude& att_est);
  void start_leg(const Eigen::Isometry3d& X_t_est);
  void return_toward_park(const Eigen::Isometry3d& X_t_est, const kin::FlngAttitude& att_est);
  [[nodiscard]] Eigen::Vector3d way_point_in_front(const Eigen::Isometry3d& X_t_est) const;
  bool chase(const Eigen::Vector3d& way, double lead, const Eigen::Isometry3d& X_t_est,
             const kin::FlngAttitude& att_est,
             double speed_m_s = std::numeric_limits<double>::infinity());
  void reset_drive(const std::array<otg::State, 4>& start, double t);
  void watch_following_error(double t, const std::array<otg::Sample, 4>& reference);
  // The future manifold's samples at stop_at_ (t + span k / kStopSamples, k = 1..): true when
  // the predictor gave them (stop_predicted_); the pose of sample k [R_0] and the attitude.
  bool sample_future(double t, double span);
  void future_manifold(int k, bool predicted, double t, const Eigen::Isometry3d& X_m_est,
                       const kin::FlngAttitude& att_est, Eigen::Isometry3d& X,
                       kin::FlngAttitude& att) const;
  [[nodiscard]] double stop_clearance(double t, double span, const JointDrive::FullStop& stop,
                                      const kin::JointReadings& q,
                                      const Eigen::Isometry3d& X_m_est,
                                      const kin::FlngAttitude& att_est);
  [[nodiscard]] double track_clearance(double t, double span, const kin::JointReadings& q,
                                       const Eigen::Isometry3d& X_m_est,
                                       const kin::FlngAttitude& att_est);
  // The arm follows the target or, on the deployment's path, the carrot (not a stop or the
  // return).
  [[nodiscard]] bool following() const noexcept;
  // Deploying on the safe path's legs (before the last stage, which tracks the target).
  [[nodiscard]] bool on_deployment_path() const noexcept;
  void watch_clearance(double t, connect::CycleInput& in, const Eigen::Isometry3d& X_m_est,
                       const kin::FlngAttitude& att_est);
  // The coupler within the plane at (1 - kDeployReach) d_p in front of the manifold X_0m [R_0].
  [[nodiscard]] bool backing_out(const Eigen::Isometry3d& X_0m) const noexcept;
  void count(const connect::CycleOutput& out);
  void event(double t, std::string what) { log_.events.push_back({t, std::move(what)}); }

  const ConnectionScenario& sc_;
  const ManifoldMotion* oracle_;
  const kin::ArmModel model_;
  const double te_, tp_;
  const int H_, steps_;
  std::array<double, 4> park_{}, q_min_{}, q_max_{};
  connect::Procedure procedure_;
  JointDrive drive_;
  std::unique_ptr<PosePrediction> prediction_;  // fed with the total station's measurements
  std::vector<PoseVector> predicted_;
  std::vector<double> predicted_at_;
  std::unique_ptr<JointControllers> commander_;
  long k_ = 0;  // the cycle
  // The arm.
  std::array<double, 4> q_target_{};
  std::array<otg::Sample, 4> q_{};  // the encoders and the measured speeds
  std::array<otg::Sample, 4> last_reference_{};
  bool freewheel_ = false;  // the last cycle's references were the arm's own (clamped)
  bool servo_on_clamp_ = false;  // ... through the joint controllers (disconnecting)
  int freewheel_cycles_ = 0;
  // The clearance monitor (clearance.hpp): absent without the arm file's collision geometry.
  std::optional<ArmCollisionModel> collision_;
  InstallationGeometry installation_;
  // How much of the clearance a stop begun now uses up and how much the present closing
  // would use up over the stop's time [m] (watch_clearance), refreshed with every
  // total-station sample; the clearance's closing speed [m/s] and the estimated manifold's
  // velocity in R_0 [m/s] (both smoothed), and the previous sample's values.
  double stop_distance_m_ = 0.0, closing_distance_m_ = 0.0, closing_m_s_ = 0.0;
  // The deployment's speed limit along its leg [m/s] (speed and separation monitoring,
  // deploy_toward): the clearance above the warning level covered in the stop's time span_s_
  // [s] (watch_clearance); and the carrot's position along the leg [m] (chase).
  double deploy_speed_m_s_ = std::numeric_limits<double>::infinity(), span_s_ = 0.0;
  double carrot_along_m_ = 0.0;
  Eigen::Vector3d carrot_from_target_ = Eigen::Vector3d::Zero();  // the last carrot, R_0 [m]
  double clearance_prev_m_ = std::numeric_limits<double>::infinity();
  Eigen::Vector3d manifold_velocity_ = Eigen::Vector3d::Zero(), manifold_prev_p_;
  double manifold_prev_t_ = -1.0;
  bool leaving_no_go_ = false;  // the coupler still in the no-go volume it entered to connect
  static constexpr int kStopSamples = 8;  // the stop's time samples of stop_clearance
  std::array<double, kStopSamples> stop_at_{};
  std::vector<PoseVector> stop_predicted_ = std::vector<PoseVector>(kStopSamples);
  static constexpr double kRetreatStartS = 1.0;  // chosen: from the retreat to moving away
  static constexpr double kManifoldVelocityTauS = 0.5;  // chosen: the velocity's smoothing
  bool following_error_ = false;
  bool process_fault_ = false;
  kin::JointReadings readings_;
  Eigen::Vector3d rel_prev_;
  double rel_prev_t_ = 0.0, relative_speed_ = 0.0;
  // The procedure and the bookkeeping.
  std::array<connect::SensorStatus, connect::kSensorCount> sensors_{};  // the last cycle's
  const char* command_source_ = nullptr;  // this cycle's (ControllerInput::command_source)
  bool deployed_ = false, drive_fault_ = false;
  bool planning_ = false;  // the predictive planner drives the joints (near the target)
  bool plan_now_ = false;  // plan in this cycle (the drive has just taken over)
  // The safe deployment path: its stage (0 down to the way point in front of and above the
  // target, 1 onto the target, 2 on it) and its sizes in units of d_p (chosen).
  static constexpr int kDeployStages = 2;
  static constexpr double kDeployMargin = 0.5, kDeployHeight = 2.0, kDeployLead = 1.0,
                          kFinalLead = 0.1, kDeployReach = 0.25;
  int deploy_stage_ = 0;
  int return_stage_ = 0;  // return: 0 back out to d_p, 1 up to the way point, 2 to the park
  bool leg_started_ = false;
  connect::Phase phase_before_drive_ = connect::Phase::Parked;
  Eigen::Vector3d leg_start_from_target_ = Eigen::Vector3d::Zero();  // R_0 [m]
  std::array<connect::Alarm, connect::kAlarmCauseCount> last_alarm_{};
  std::array<double, connect::kAlarmCauseCount> last_alarm_t_{};
  long fallbacks_before_ = 0;
};

ConnectionController::Impl::Impl(const ConnectionScenario& sc, const ManifoldMotion* oracle,
                                 const PoseVector& manifold_at_start)
    : estimates_(sc.total_station, sc.imu, manifold_at_start),
      sc_(sc),
      oracle_(sc.reference == HorizonReference::Oracle ? oracle : nullptr),
      model_(sc.arm_model()),
      te_(sc.controller_period_s),
      tp_(sc.planner.planning_period_s),
      H_(sc.planner.horizon),
      steps_(sc.planning_steps()),
      procedure_(sc.procedure),
      drive_(model_, sc.controller_period_s, sc.planner_kind, sc.planner),
      predicted_(static_cast<std::size_t>(sc.planner.horizon)),
      predicted_at_(static_cast<std::size_t>(sc.planner.horizon)),
      commander_(make_joint_controllers(sc.joints, model_, sc.controller_period_s)) {
  if (sc.reference == HorizonReference::Oracle && !oracle) {
    throw std::invalid_argument("scenario '" + sc.name + "': planning.reference = oracle needs "
                                "the true future of a simulation; a controller of a real arm "
                                "uses predicted (or persistence)");
  }
  for (int j = 0; j < 4; ++j) {
    const kin::JointSpec& spec = model_.joints[kin::kActuatedJoints[j]];
    park_[j] = model_.parking[kin::kActuatedJoints[j]];
    q_min_[j] = spec.min_rad;
    q_max_[j] = spec.max_rad;
  }
  log_.metrics.tolerance_m = model_.position_tolerance_m;
  log_.metrics.joints = sc.joints;
  std::array<otg::State, 4> start{};
  for (int j = 0; j < 4; ++j) start[j] = {park_[j], 0.0, 0.0};
  if (const otg::Status s = drive_.reset(start); !s.ok()) {
    throw std::invalid_argument("scenario '" + sc.name + "': the parking pose is refused by the "
                                "trajectory generator: " + otg::describe(s));
  }
  if (sc.reference == HorizonReference::Predicted) prediction_ = make_scenario_prediction(sc);
  if (model_.collision) {
    collision_.emplace(model_);
    installation_ = scenario_installation(sc, model_);
    log_.metrics.clearance.monitored = true;
  }
  commander_->reset(park_);
  q_target_ = park_;
  for (int j = 0; j < 4; ++j) {
    q_[j] = {park_[j], 0.0, 0.0, 0.0};
    last_reference_[j] = q_[j];
  }
  readings_ = model_.parking;
  coupler_prev_ = kin::forward_kinematics(model_, readings_, {}).translation();
  rel_prev_ = coupler_prev_ - pose_from_vector(manifold_at_start).translation();
  last_alarm_t_.fill(-1e9);
}

// The cycle's measurements: the encoders (with the speeds the joint controllers measured, or,
// when the arm followed the manifold passively with the valves centred, their differences), the following-error
// monitor, the sensors through their watchdogs (the good samples to the prediction), and the
// coupler from the encoders and the estimated attitude.
void ConnectionController::Impl::measure(const ControllerInput& input) {
  const std::array<double, 4> v = commander_->measured_velocity_rad_s();
  for (int j = 0; j < 4; ++j) {
    const double q = input.encoders_rad[j];
    if (freewheel_ && !servo_on_clamp_) {  // no controller: the encoders' differences
      q_[j] = {q, freewheel_cycles_ > 0 ? (q - q_[j].p) / te_ : 0.0, 0.0, 0.0};
    } else {
      q_[j] = {q, v[j], 0.0, 0.0};
    }
  }
  freewheel_cycles_ = freewheel_ ? freewheel_cycles_ + 1 : 0;
  if (!freewheel_ && k_ > 0) watch_following_error(input.t_s, last_reference_);
  if (input.process_fault && !process_fault_) {
    event(input.t_s, std::string("controller fault: ") + input.process_fault + ": the joints stop");
    drive_fault_ = true;
  }
  process_fault_ = input.process_fault != nullptr;
  estimates_.observe(input.t_s, input.total_station, input.imu);
  if (prediction_ && estimates_.total_station_updated()) {
    prediction_->observe(input.t_s, estimates_.total_station());
  }
  const std::array<double, 3>& imu = estimates_.imu();
  readings_.theta_rad = 0.0;
  for (int j = 0; j < 4; ++j) readings_[kin::kActuatedJoints[j]] = q_[j].p;
  coupler_prev_ =
      kin::forward_kinematics(model_, readings_, {imu[0], imu[1], imu[2]}).translation();
}

ControllerCycle ConnectionController::Impl::cycle(const ControllerInput& input) {
  const double t = input.t_s;
  measure(input);
  const Eigen::Isometry3d X_m_est = pose_from_vector(estimates_.total_station());
  const std::array<double, 3>& imu = estimates_.imu();
  const kin::FlngAttitude att_est{imu[0], imu[1], imu[2]};
  const Eigen::Isometry3d X_t_est =
      kin::target_in_front_of_manifold(X_m_est, procedure_.target_distance());
  const connect::CycleInput in = procedure_input(input, X_t_est, X_m_est, att_est);
  const connect::CycleOutput out = procedure_.update(in);
  command_source_ = input.command_source;
  log(t, in, out);
  ControllerCycle c;
  c.joints = drive(k_, t, out, X_t_est, att_est);
  count(out);
  c.status = {out,      procedure_.target_distance(), q_target_,         leaving_no_go_,
              deployed_, sensors_,                   true,               in.clearance_m,
              in.clearance_stop_distance_m, in.clearance_closing_m};
  ++k_;
  return c;
}

void ConnectionController::Impl::start_from(const std::array<double, 4>& encoders) {
  std::array<otg::State, 4> hold{};
  for (int j = 0; j < 4; ++j) {
    hold[j] = {encoders[j], 0.0, 0.0};
    q_[j] = {encoders[j], 0.0, 0.0, 0.0};
    last_reference_[j] = q_[j];
  }
  q_target_ = encoders;
  reset_drive(hold, 0.0);
  drive_.set_setpoints(encoders);
  commander_->reset(encoders);
}

// The cycle in the phase's statistics the controller keeps: cycles with an alarm, planner
// fallbacks.
void ConnectionController::Impl::count(const connect::CycleOutput& out) {
  PhaseStats& ps = log_.metrics.phases[static_cast<int>(phase_)];
  if (out.alarm != connect::Alarm::None) ++ps.alarms;
  const long fallbacks_now = drive_.fallbacks();
  ps.fallbacks += fallbacks_now - fallbacks_before_;
  fallbacks_before_ = fallbacks_now;
  log_.metrics.fallbacks = fallbacks_now;
  log_.metrics.limit_violations = drive_.limit_violations();
  log_.metrics.generator_failures = drive_.generator_failures();
  log_.metrics.outliers_rejected = estimates_.outliers_rejected();
  log_.metrics.final_phase = connect::to_string(phase_);
}

connect::CycleInput ConnectionController::Impl::procedure_input(
    const ControllerInput& input, const Eigen::Isometry3d& X_t_est,
    const Eigen::Isometry3d& X_m_est, const kin::FlngAttitude& att_est) {
  const double t = input.t_s;
  connect::CycleInput in;
  in.time_s = t;
  in.coupler_error_m = (coupler_prev_ - X_t_est.translation()).norm();
  // The coupler-manifold relative speed, over the interval between two total-station samples:
  // the estimate holds between them, and differentiating it every cycle would see each new
  // sample as a jump (a speed that grows as the controller period shrinks).
  if (estimates_.total_station_updated()) {
    const Eigen::Vector3d rel_now = coupler_prev_ - X_m_est.translation();
    if (t > rel_prev_t_) relative_speed_ = (rel_now - rel_prev_).norm() / (t - rel_prev_t_);
    rel_prev_ = rel_now;
    rel_prev_t_ = t;
  }
  in.relative_speed_m_s = relative_speed_;
  in.joint_margin_rad = 1e9;
  in.joints_at_rest = true;
  in.at_park = true;
  // At rest: the generator's references exactly (they come to rest in finite time) and the
  // encoders' speeds within the rest tolerance (a real joint settles, it does not stop dead);
  // at the parking pose: the references on it and the encoders within the rest tolerance.
  for (int j = 0; j < 4; ++j) {
    in.joint_margin_rad = std::min({in.joint_margin_rad, q_[j].p - q_min_[j], q_max_[j] - q_[j].p});
    const otg::Sample ref = drive_.state(j);
    in.joints_at_rest = in.joints_at_rest && ref.v == 0.0 && ref.a == 0.0 &&
                        std::fabs(q_[j].v) <= kRestSpeedRadS;
    in.at_park = in.at_park && std::fabs(ref.p - park_[j]) < 1e-9 &&
                 std::fabs(q_[j].p - park_[j]) <= kRestPositionRad;
  }
  in.at_park = in.at_park && in.joints_at_rest;
  in.sensors = {estimates_.total_station_status(t), estimates_.imu_status(t),
                input.encoders_lost ? connect::SensorStatus::Missing : connect::SensorStatus::Ok,
                connect::SensorStatus::Ok};
  sensors_ = in.sensors;
  in.drive_fault = drive_fault_;
  drive_fault_ = false;
  watch_clearance(t, in, X_m_est, att_est);
  deploy_speed_m_s_ =
      std::isfinite(in.clearance_m) && span_s_ > 0.0
          ? std::max(0.0, in.clearance_m - procedure_.options().clearance_warning_m) / span_s_
          : std::numeric_limits<double>::infinity();
  in.command = input.command;
  return in;
}

// Commands, alarms (each cause on its own, with its value and threshold) and phase changes in
// the event log and the metrics.
void ConnectionController::Impl::log(double t, const connect::CycleInput& in, const connect::CycleOutput& out) {
  ConnectionMetrics& m = log_.metrics;
  if (in.command != connect::Command::None) {
    event(t, std::string("command ") + connect::to_string(in.command) +
                 (command_source_ != nullptr ? std::string(" (") + command_source_ + ")" : "") +
                 (out.command_refused ? std::string(" refused: ") + out.reason : ""));
    if (out.command_refused) ++m.refused_commands;
    if (in.command == connect::Command::Deploy && !out.command_refused) deployed_ = true;
  }
  // A cause's alarm is logged when its level rises (a level that comes and goes within a
  // second is logged once).
  for (int c = 0; c < connect::kAlarmCauseCount; ++c) {
    const connect::AlarmCondition& cond = out.alarms[c];
    AlarmStats& stats = m.alarms[c];
    if (cond.level == connect::Alarm::None) {
      if (t - last_alarm_t_[c] > 1.0) last_alarm_[c] = connect::Alarm::None;
      continue;
    }
    ++stats.cycles;
    if (static_cast<int>(cond.level) > static_cast<int>(stats.worst)) {
      stats.worst = cond.level;
      stats.value = cond.value;
      stats.threshold = cond.threshold;
    }
    if (static_cast<int>(cond.level) > static_cast<int>(last_alarm_[c])) {
      event(t, describe_alarm(static_cast<connect::AlarmCause>(c), cond));
      ++stats.events;
      last_alarm_[c] = cond.level;
    }
    last_alarm_t_[c] = t;
  }
  if (out.phase != phase_) {
    if (out.phase == connect::Phase::Stopping) {
      ++m.stops;
      ++m.phases[static_cast<int>(phase_)].stops;
    }
    event(t, std::string("phase ") + connect::to_string(phase_) + " -> " +
                 connect::to_string(out.phase) + " (" + out.reason + ")");
    phase_ = out.phase;
    phase_since_ = t;
  }
}

// The drive from a new state (after the passive motion when clamped); a start the generator
// refuses makes the drive stop from it (counted and logged as a generator failure).
void ConnectionController::Impl::reset_drive(const std::array<otg::State, 4>& start, double t) {
  if (const otg::Status s = drive_.reset(start); !s.ok()) {
    event(t, "generator failure: " + otg::describe(s) + ": the joints stop");
    drive_fault_ = true;
  }
}

// The joints' command for this cycle: the drive's references (stop, park, or following the
// target) through the joint controllers. Clamped, the arm goes where the manifold takes it, and
// the references are its own measured motion: in freewheel (the hydraulics compliant) with the
// valves centred; disconnecting, until the clamp opens, through the joint controllers, so that
// they already move the joints with the manifold when it lets go (bumpless: following the
// estimated target instead, the servo would push against the clamp and lunge at the opening).
JointCommand ConnectionController::Impl::drive(long k, double t, const connect::CycleOutput& out,
                                               const Eigen::Isometry3d& X_t_est,
                                               const kin::FlngAttitude& att_est) {
  std::array<double, 4> encoders{};
  for (int j = 0; j < 4; ++j) encoders[j] = q_[j].p;
  if (out.freewheel || out.clamp_closed) {
    std::array<otg::Sample, 4> own{};
    for (int j = 0; j < 4; ++j) own[j] = {q_[j].p, q_[j].v, 0.0, 0.0};
    JointCommand c;
    if (out.freewheel) {
      c.reference = own;
    } else {
      // From centred valves, the controllers restart at the encoders (their speed fit too).
      if (freewheel_ && !servo_on_clamp_) commander_->reset(encoders);
      c = commander_->command(own, encoders);
    }
    last_reference_ = own;
    freewheel_ = true;
    servo_on_clamp_ = !out.freewheel;
    return c;
  }
  if (freewheel_) {  // the drive takes over from the passive state (the joints from centred valves)
    std::array<otg::State, 4> s{};
    for (int j = 0; j < 4; ++j) s[j] = {q_[j].p, q_[j].v, 0.0};
    reset_drive(s, t);
    if (!servo_on_clamp_) commander_->reset(encoders);
    freewheel_ = false;
    servo_on_clamp_ = false;
    plan_now_ = true;  // not at the next planning instant: the reset drive would brake till then
  }
  if (out.stop) {
    drive_.stop();
  } else if (drive_.stopping()) {
    drive_.release_stop();
  }
  if (!out.track_target || out.stop) planning_ = false;
  if (out.phase != phase_before_drive_) leg_started_ = false;
  if (out.phase != connect::Phase::Deploying) deploy_stage_ = 0;
  if (out.phase != connect::Phase::Returning) return_stage_ = 0;
  phase_before_drive_ = out.phase;
  if (out.go_to_park) {
    if (sc_.deployment == ConnectionScenario::Deployment::SafePath) {
      return_toward_park(X_t_est, att_est);
    } else {
      drive_.set_setpoints(park_);
    }
  } else if (out.track_target && !out.stop) {
    follow_target(k, t, X_t_est, att_est);
  }
  const JointDrive::Cycle cycle = drive_.step();
  if (cycle.generator_failed) {
    event(t, "generator failure: " + otg::describe(cycle.status) +
                 ": the joints stop from the last good reference");
    drive_fault_ = true;
  }
  last_reference_ = cycle.reference;
  return commander_->command(cycle.reference, encoders);
}
bool ConnectionController::Impl::on_deployment_path() const noexcept {
  return phase_ == connect::Phase::Deploying && deploy_stage_ < kDeployStages &&
         sc_.deployment == ConnectionScenario::Deployment::SafePath;
}

bool ConnectionController::Impl::following() const noexcept {
  using connect::Phase;
  return phase_ == Phase::Deploying || phase_ == Phase::Pursuit || phase_ == Phase::Approach ||
         phase_ == Phase::Flanging || phase_ == Phase::Disconnecting;
}

bool ConnectionController::Impl::backing_out(const Eigen::Isometry3d& X_0m) const noexcept {
  const double d_p = sc_.procedure.pursuit_distance_m;
  return coupler_prev_.y() - X_0m.translation().y() < (1.0 - kDeployReach) * d_p;
}

// The clearance a stop begun at t leaves [m]: the smallest, over the stop's span [s], between
// the braking arm and the obstacles where they will be. The arm goes from its encoders' angles
// to where the drive's full stop brings it (straight in joint space); held (stopped), it stays.
// The manifold moves as the scenario's future says (the oracle's true motion, or the
// predictor's), and without one, on at the estimated velocity.
bool ConnectionController::Impl::sample_future(double t, double span) {
  for (int k = 0; k < kStopSamples; ++k) stop_at_[k] = t + span * (k + 1) / kStopSamples;
  return prediction_ && prediction_->predict(stop_at_, stop_predicted_);
}

void ConnectionController::Impl::future_manifold(int k, bool predicted, double t,
                                                 const Eigen::Isometry3d& X_m_est,
                                                 const kin::FlngAttitude& att_est,
                                                 Eigen::Isometry3d& X, kin::FlngAttitude& att) const {
  X = X_m_est;
  att = att_est;
  if (predicted) {
    X = pose_from_vector(stop_predicted_[static_cast<std::size_t>(k)]);
  } else if (oracle_) {
    const ManifoldSample f = oracle_->at(stop_at_[k]);
    X = f.X_0m;
    att = f.attitude;
  } else {
    X.translation() += manifold_velocity_ * (stop_at_[k] - t);
  }
}

double ConnectionController::Impl::stop_clearance(double t, double span, const JointDrive::FullStop& stop,
                                     const kin::JointReadings& q,
                                     const Eigen::Isometry3d& X_m_est,
                                     const kin::FlngAttitude& att_est) {
  const bool held = phase_ == connect::Phase::Stopped;
  const bool predicted = sample_future(t, span);
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kStopSamples; ++k) {
    const double s = static_cast<double>(k + 1) / kStopSamples;
    kin::JointReadings qk = q;
    if (!held) {
      for (int j = 0; j < 4; ++j) {
        const int a = kin::kActuatedJoints[j];
        qk[a] = q[a] + s * (stop.positions[j] - q[a]);
      }
    }
    Eigen::Isometry3d X;
    kin::FlngAttitude att;
    future_manifold(k, predicted, t, X_m_est, att_est, X, att);
    smallest = std::min(smallest, monitored_clearance(evaluate(*collision_, installation_, qk, att, X), phase_, leaving_no_go_));
  }
  return smallest;
}

// The clearance the arm keeps over the span [s] if it goes on as it does: following the
// target, or on the deployment's path the carrot (which moves with the target), where the
// manifold will be (the scenario's future, as stop_clearance), with its present joint-space
// following error held. The arm's shape changes as it follows the manifold (the outboard arm
// over the LNGC's rail as the manifold heaves): a closing that the following itself will undo
// is not a danger; a target or a path that leads the arm into an obstacle, or an arm already
// behind it (the error held), is.
double ConnectionController::Impl::track_clearance(double t, double span, const kin::JointReadings& q,
                                                   const Eigen::Isometry3d& X_m_est,
                                                   const kin::FlngAttitude& att_est) {
  const Eigen::Vector3d offset = on_deployment_path() ? carrot_from_target_ : Eigen::Vector3d::Zero();
  // The point followed now, whose IK the joints' error is taken against.
  Eigen::Isometry3d followed = kin::target_in_front_of_manifold(X_m_est, procedure_.target_distance());
  followed.translation() += offset;
  const kin::IkResult now = kin::inverse_kinematics(model_, followed, att_est);
  if (!now.ok()) {  // no followed pose to take the error against: the clearance now
    return monitored_clearance(evaluate(*collision_, installation_, q, att_est, X_m_est), phase_,
                               leaving_no_go_);
  }
  const bool predicted = sample_future(t, span);
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kStopSamples; ++k) {
    Eigen::Isometry3d X;
    kin::FlngAttitude att;
    future_manifold(k, predicted, t, X_m_est, att_est, X, att);
    Eigen::Isometry3d X_f = kin::target_in_front_of_manifold(X, procedure_.target_distance_at(stop_at_[k]));
    X_f.translation() += offset;
    const kin::IkResult ik = kin::inverse_kinematics(model_, X_f, att);
    kin::JointReadings qk = q;
    if (ik.ok()) {
      for (int j = 0; j < 4; ++j) {
        const int a = kin::kActuatedJoints[j];
        qk[a] = ik.physical().readings[a] + (q[a] - now.physical().readings[a]);
      }
    }
    smallest = std::min(smallest, monitored_clearance(evaluate(*collision_, installation_, qk, att, X), phase_, leaving_no_go_));
  }
  return smallest;
}

// The clearance monitor, on what the controller knows (the encoders, the estimated manifold and
// attitude): the phase's clearance now and, refreshed with every total-station sample, how
// much of it a stop begun now uses up (the stop followed against the manifold's future:
// stop_clearance) and how much the arm's present motion would over the stop's time (a
// following arm: where the followed point takes it, track_clearance; the conservative monitor,
// and a stopped or returning arm: the clearance's closing speed, smoothed, held). The first
// sees a stopped arm the manifold will come at; the second an arm that closes on an obstacle.
void ConnectionController::Impl::watch_clearance(double t, connect::CycleInput& in,
                                    const Eigen::Isometry3d& X_m_est,
                                    const kin::FlngAttitude& att_est) {
  if (!collision_) return;
  kin::JointReadings q = readings_;
  for (int j = 0; j < 4; ++j) q[kin::kActuatedJoints[j]] = q_[j].p;
  const ClearanceReport now = evaluate(*collision_, installation_, q, att_est, X_m_est);
  leaving_no_go_ = connecting_phase(phase_) || (leaving_no_go_ && backing_out(X_m_est));
  const double c = monitored_clearance(now, phase_, leaving_no_go_);
  in.clearance_m = c;
  if (estimates_.total_station_updated()) {
    const Eigen::Vector3d p = X_m_est.translation();
    if (manifold_prev_t_ >= 0.0 && t > manifold_prev_t_) {
      // Smoothed over about kManifoldVelocityTauS: the samples' noise differentiated is large.
      const double dt = t - manifold_prev_t_, w = dt / (dt + kManifoldVelocityTauS);
      manifold_velocity_ += w * ((p - manifold_prev_p_) / dt - manifold_velocity_);
      if (std::isfinite(c) && std::isfinite(clearance_prev_m_)) {
        closing_m_s_ += w * ((clearance_prev_m_ - c) / dt - closing_m_s_);
      }
    }
    clearance_prev_m_ = c;
    manifold_prev_p_ = p;
    manifold_prev_t_ = t;
    // The span: the joints' response lag plus the full stop's time; held, plus kRetreatStartS,
    // the time a retreat needs to move the arm.
    const JointDrive::FullStop stop = drive_.full_stop();
    const double span = commander_->response_lag_s() +
                        (phase_ == connect::Phase::Stopped ? kRetreatStartS : stop.time_s);
    span_s_ = span;
    stop_distance_m_ = std::max(0.0, c - stop_clearance(t, span, stop, q, X_m_est, att_est));
    const bool judged_on_following =
        following() && !procedure_.options().clearance_conservative;
    closing_distance_m_ =
        std::max(0.0, judged_on_following ? c - track_clearance(t, span, q, X_m_est, att_est)
                                          : closing_m_s_ * span);
  }
  in.clearance_stop_distance_m = stop_distance_m_;
  in.clearance_closing_m = closing_distance_m_;
}

// The encoders against the last cycle's references: the monitor that makes a joint that no
// longer follows (a stall, a load beyond the cylinder, a valve fault) a drive fault, so that
// the procedure stops the arm.
void ConnectionController::Impl::watch_following_error(double t, const std::array<otg::Sample, 4>& reference) {
  ConnectionMetrics& m = log_.metrics;
  bool beyond = false;
  int worst = 0;
  double worst_err = 0.0;
  for (int j = 0; j < 4; ++j) {
    const double err = std::fabs(q_[j].p - reference[j].p);
    if (err > worst_err) worst_err = err, worst = j;
    beyond = beyond || err > kFollowingErrorLimitRad;
  }
  if (beyond && !following_error_) {
    event(t, std::string("joint following error: ") + kin::kActuatedJointNames[worst] + " " +
                 three_digits(worst_err * 180.0 / 3.141592653589793) + " deg > " +
                 three_digits(kFollowingErrorLimitRad * 180.0 / 3.141592653589793) +
                 " deg: the joints stop");
    ++m.following_error_stops;
    drive_fault_ = true;
  }
  following_error_ = beyond;
}

// Set-points toward the target: time-optimal when far, predictive planning near it.
void ConnectionController::Impl::follow_target(long k, double t, const Eigen::Isometry3d& X_t_est,
                                  const kin::FlngAttitude& att_est) {
  const kin::IkResult ik = kin::inverse_kinematics(model_, X_t_est, att_est);
  if (ik.ok()) {
    for (int j = 0; j < 4; ++j) q_target_[j] = ik.physical().readings[kin::kActuatedJoints[j]];
  } else {
    ++log_.metrics.ik_failures;
  }
  if (on_deployment_path()) {
    deploy_toward(X_t_est, att_est);
    return;
  }
  // Near the target the joints are driven time-optimally toward the moving target until every
  // joint can reach it within the planner's horizon (a receding-horizon plan that cannot see
  // its own braking overshoots); then planning takes over (latched: it stays on until the arm
  // leaves the target).
  if (!planning_) planning_ = drive_.can_reach_within(q_target_, H_ * tp_);
  if (sc_.planner_kind == PlannerKind::Reactive || !planning_) {
    drive_.set_setpoints(q_target_);
    return;
  }
  if (k % steps_ != 0 && !plan_now_) return;
  plan_now_ = false;
  fill_horizon_reference(t, att_est);
  drive_.plan();
}

// The deployment from the parking pose (Sec. 1.3.1.2) along a safe path in R_0: from the
// parking pose (high above the manifold) straight down to a way point on the FLNG's side of the
// plane at d_p in front of the manifold and above the target (y_t + kDeployMargin d_p,
// z_t + kDeployHeight d_p), then onto the target: the coupler comes down in front of the
// manifold, never over it. The way point moves with the (estimated) target. The joints chase a
// carrot kDeployLead d_p ahead of the coupler on the way down, kFinalLead d_p on the last leg
// (so that the arm arrives slowly enough to stop at the target, not beyond it): every
// generator plans to stop at the carrot, so the coupler keeps to the path within a corridor and
// at a speed the joints can brake. Near an obstacle the carrot moves along the leg no faster
// than the clearance above the warning level can be covered in a stop's time (speed and
// separation monitoring): the arm slows down as it comes closer, and so does its stop, rather
// than run into the clearance alarm.
void ConnectionController::Impl::deploy_toward(const Eigen::Isometry3d& X_t_est, const kin::FlngAttitude& att_est) {
  const Eigen::Vector3d way =
      deploy_stage_ == 0 ? way_point_in_front(X_t_est) : Eigen::Vector3d(X_t_est.translation());
  if (!leg_started_) start_leg(X_t_est);
  if (chase(way, deploy_stage_ == 0 ? kDeployLead : kFinalLead, X_t_est, att_est,
            deploy_speed_m_s_)) {
    ++deploy_stage_;
    leg_started_ = false;
  }
}

// A leg of the path starts at the coupler; its start moves with the target.
void ConnectionController::Impl::start_leg(const Eigen::Isometry3d& X_t_est) {
  leg_start_from_target_ = coupler_prev_ - X_t_est.translation();
  leg_started_ = true;
  carrot_along_m_ = 0.0;
}

// The return to the parking pose, the deployment's path backwards: a coupler inside the plane
// at d_p in front of the manifold and below the way point (stopped during the connection)
// first backs straight out to that plane, at its height relative to the manifold (rising at
// once would sweep it up the flange's face); a coupler below the way point then goes back up
// to it (never over the manifold); then the joints go to the parking pose.
void ConnectionController::Impl::return_toward_park(const Eigen::Isometry3d& X_t_est,
                                       const kin::FlngAttitude& att_est) {
  const double d_p = sc_.procedure.pursuit_distance_m, d = procedure_.target_distance();
  Eigen::Isometry3d X_pursuit = X_t_est;
  X_pursuit.translation() += (d_p - d) * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d way = way_point_in_front(X_pursuit);
  const bool below_way = coupler_prev_.z() < way.z() - kDeployReach * d_p;
  if (return_stage_ == 0) {
    if (below_way && backing_out(kin::target_in_front_of_manifold(X_t_est, -d))) {
      if (!leg_started_) start_leg(X_t_est);
      Eigen::Vector3d out = X_pursuit.translation();
      out.z() = X_t_est.translation().z() + leg_start_from_target_.z();
      if (!chase(out, kDeployLead, X_t_est, att_est)) return;
    }
    return_stage_ = 1;
    leg_started_ = false;
  }
  if (return_stage_ == 1 && below_way) {
    if (!leg_started_) start_leg(X_t_est);
    if (!chase(way, kDeployLead, X_t_est, att_est)) return;
  }
  return_stage_ = 2;
  drive_.set_setpoints(park_);
}

// The deployment's way point in R_0: on the FLNG's side of the plane at d_p in front of the
// manifold and above the target (y_t + kDeployMargin d_p, z_t + kDeployHeight d_p).
Eigen::Vector3d ConnectionController::Impl::way_point_in_front(const Eigen::Isometry3d& X_t_est) const {
  const double d_p = sc_.procedure.pursuit_distance_m;
  const Eigen::Vector3d p_t = X_t_est.translation();
  return {p_t.x(), p_t.y() + kDeployMargin * d_p, p_t.z() + kDeployHeight * d_p};
}

// Set-points toward the carrot: on the leg's straight line from its start to `way` [R_0, m],
// `lead` d_p beyond the coupler's projection on it (a coupler off the line is pulled back to
// it), and advancing along the line by at most `speed_m_s` per second, in the target's
// orientation. True once the coupler is within kDeployReach d_p of `way`. An unreachable
// carrot keeps the previous set-points (counted).
bool ConnectionController::Impl::chase(const Eigen::Vector3d& way, double lead, const Eigen::Isometry3d& X_t_est,
                          const kin::FlngAttitude& att_est, double speed_m_s) {
  const double d_p = sc_.procedure.pursuit_distance_m;
  const Eigen::Vector3d& c = coupler_prev_;
  const Eigen::Vector3d to_way = way - c;
  const Eigen::Vector3d start = X_t_est.translation() + leg_start_from_target_;
  const Eigen::Vector3d line = way - start;
  const double length = line.norm();
  Eigen::Isometry3d carrot = X_t_est;
  if (length <= kDeployReach * d_p) {
    carrot.translation() = way;
  } else {
    const Eigen::Vector3d u = line / length;
    const double along = std::clamp((c - start).dot(u), 0.0, length);
    carrot_along_m_ = std::min({along + lead * d_p, length, carrot_along_m_ + speed_m_s * te_});
    carrot.translation() = start + carrot_along_m_ * u;
  }
  carrot_from_target_ = carrot.translation() - X_t_est.translation();
  const kin::IkResult ik = kin::inverse_kinematics(model_, carrot, att_est);
  if (ik.ok()) {
    JointValues q{};
    for (int j = 0; j < 4; ++j) q[j] = ik.physical().readings[kin::kActuatedJoints[j]];
    drive_.set_setpoints(q);
  } else {
    ++log_.metrics.ik_failures;
  }
  return to_way.norm() <= kDeployReach * d_p;
}

// The joint targets over the horizon, w: IK of the predicted (or true, or held) future target.
void ConnectionController::Impl::fill_horizon_reference(double t, const kin::FlngAttitude& att_est) {
  std::array<double, 4> qi = q_target_;
  bool have_prediction = false;
  if (prediction_) {
    for (int i = 0; i < H_; ++i) predicted_at_[i] = t + (i + 1) * tp_;
    have_prediction = prediction_->predict(predicted_at_, predicted_);
  }
  for (int i = 0; i < H_; ++i) {
    const double d_future = procedure_.target_distance_at(t + (i + 1) * tp_);
    kin::IkResult fi;
    bool solved = false;
    if (have_prediction) {
      fi = kin::inverse_kinematics(
          model_, kin::target_in_front_of_manifold(pose_from_vector(predicted_[i]), d_future),
          att_est);
      solved = true;
    } else if (oracle_) {
      const ManifoldSample f = oracle_->at(t + (i + 1) * tp_);
      fi = kin::inverse_kinematics(model_, kin::target_in_front_of_manifold(f.X_0m, d_future),
                                   f.attitude);
      solved = true;
    }
    if (solved && fi.ok()) {
      for (int j = 0; j < 4; ++j) qi[j] = fi.physical().readings[kin::kActuatedJoints[j]];
    }
    for (int j = 0; j < 4; ++j) drive_.reference(j)[static_cast<std::size_t>(i)] = qi[j];
  }
}


ConnectionController::ConnectionController(const ConnectionScenario& scenario,
                                           const ManifoldMotion* oracle,
                                           const PoseVector& manifold_at_start)
    : impl_(std::make_unique<Impl>(scenario, oracle, manifold_at_start)) {}
ConnectionController::~ConnectionController() = default;

void ConnectionController::start_from(const std::array<double, kArmActuatedJoints>& encoders_rad) {
  impl_->start_from(encoders_rad);
}

ControllerCycle ConnectionController::cycle(const ControllerInput& input) {
  return impl_->cycle(input);
}
const ControllerLog& ConnectionController::log() const noexcept { return impl_->log_; }
ControllerLog ConnectionController::finish() { return std::move(impl_->log_); }
connect::Phase ConnectionController::phase() const noexcept { return impl_->phase_; }
const Eigen::Vector3d& ConnectionController::coupler_estimate() const noexcept {
  return impl_->coupler_prev_;
}
const std::array<double, 3>& ConnectionController::attitude_estimate() const noexcept {
  return impl_->estimates_.imu();
}
double ConnectionController::phase_since_s() const noexcept { return impl_->phase_since_; }
const PoseVector& ConnectionController::manifold_estimate() const noexcept {
  return impl_->estimates_.total_station();
}

}  // namespace mla::sim
