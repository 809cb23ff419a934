#include "mla/sim/connection_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mla/connect/alarm_text.hpp"
#include "mla/sim/connection_recorder.hpp"
#include "mla/sea/pose.hpp"

namespace mla::sim {

using connect::three_digits;

class ConnectionPlant::Impl {
 public:
  explicit Impl(const ConnectionScenario& sc);
  PlantOutput sense(double t);
  void apply(double t, const ControllerCycle& c);
  const ConnectionScenario& sc_;
  const kin::ArmModel model_;
  const ManifoldMotion& motion_;
  const double te_;
  ConnectionRecorder recorder_;
  std::vector<ConnectionEvent> events_;
  connect::Phase phase_ = connect::Phase::Parked;  // the controller's, as it reports it
  bool deployed_ = false;
  std::array<double, 4> angles_{};  // the joints' true angles [rad]

 private:
  connect::Command operator_command(double t);
  void event(double t, std::string what) { events_.push_back({t, std::move(what)}); }

  FaultSchedule faults_;
  SensorSimulator sensors_;
  // The operator watches the heave on the station's good samples, as the controller does.
  SensorEstimates operator_view_;
  double heave_prev_z_ = 0.0, heave_prev_t_ = 0.0, heave_velocity_ = 0.0,
         heave_velocity_prev_ = 0.0;
  std::unique_ptr<JointPlant> joints_;
  bool freewheel_ = false;  // clamped: the arm follows the manifold passively
  double phase_since_ = 0.0;
  bool ready_to_flange_ = false;
};

ConnectionPlant::Impl::Impl(const ConnectionScenario& sc)
    : sc_(sc),
      model_(sc.arm_model()),
      motion_(*sc.motion),
      te_(sc.controller_period_s),
      recorder_(sc, model_),
      faults_(sc.faults),
      sensors_(sc.total_station, sc.imu, *sc.motion, sc.seed),
      operator_view_(sc.total_station, sc.imu, pose_vector(sc.motion->at(0.0).X_0m)),
      joints_(make_joint_plant(sc.joints, model_, sc.seed + 2000)) {
  for (int j = 0; j < 4; ++j) angles_[j] = model_.parking[kin::kActuatedJoints[j]];
  joints_->reset(angles_);
  heave_prev_z_ = operator_view_.total_station()[2];
}

// The faults that start (logged), the sensors' samples, the heave velocity the operator
// watches, and the operator's button.
PlantOutput ConnectionPlant::Impl::sense(double t) {
  faults_.update(t, phase_, phase_since_);
  for (std::size_t i : faults_.started()) {
    const Fault& f = faults_.faults()[i];
    if (f.kind == FaultKind::EmergencyStop) continue;  // logged with its command
    std::string what = std::string("fault injected: ") + to_string(f.kind) + " (faults[" +
                       std::to_string(i) + "]";
    what += std::isinf(f.duration_s) ? ", to the end)" : ", " + three_digits(f.duration_s) + " s)";
    event(t, what);
  }
  std::array<bool, 3> stuck{};
  for (std::size_t i = 0; i < faults_.faults().size(); ++i) {
    const Fault& f = faults_.faults()[i];
    if (f.kind == FaultKind::ValveStuck && faults_.active(i, t)) stuck[static_cast<std::size_t>(f.joint)] = true;
  }
  for (int j = 0; j < 3; ++j) joints_->set_valve_stuck(j, stuck[static_cast<std::size_t>(j)]);
  sensors_.sample(t, faults_);
  operator_view_.observe(t, sensors_.total_station(), sensors_.imu());
  if (operator_view_.total_station_updated() && t > heave_prev_t_) {
    const double z = operator_view_.total_station()[2];
    heave_velocity_prev_ = heave_velocity_;
    heave_velocity_ = (z - heave_prev_z_) / (t - heave_prev_t_);
    heave_prev_z_ = z;
    heave_prev_t_ = t;
  }
  PlantOutput out;
  out.total_station = sensors_.total_station();
  out.imu = sensors_.imu();
  out.encoders_rad = freewheel_ ? angles_ : joints_->encoders_rad();
  kin::JointReadings readings = model_.parking;
  for (int j = 0; j < 4; ++j) readings[kin::kActuatedJoints[j]] = angles_[j];
  const double theta = kin::style80_hanging_theta(model_, readings, motion_.at(t).attitude);
  out.inclinometer_rad = std::isfinite(theta) ? theta : 0.0;
  out.command = operator_command(t);
  return out;
}

// The operator's script, and the injected emergency stops (each fires once, at its trigger).
connect::Command ConnectionPlant::Impl::operator_command(double t) {
  const OperatorScript& op = sc_.operator_script;
  const double in_phase = t - phase_since_;
  connect::Command command = connect::Command::None;
  if (!op.scripted) {
  } else if (phase_ == connect::Phase::Parked && !deployed_ && t >= op.deploy_at_s) {
    command = connect::Command::Deploy;
  } else if (phase_ == connect::Phase::Pursuit && in_phase >= op.approach_after_s) {
    command = connect::Command::Approach;
  } else if (phase_ == connect::Phase::Approach && ready_to_flange_) {
    const bool heave_zero = (heave_velocity_ <= 0.0) != (heave_velocity_prev_ <= 0.0);
    if (!op.flange_at_heave_zero || heave_zero) command = connect::Command::Flange;
  } else if (phase_ == connect::Phase::Clamped && op.clamped_hold_s >= 0.0 &&
             in_phase >= op.clamped_hold_s) {
    command = connect::Command::Disconnect;
  } else if (phase_ == connect::Phase::Stopped && op.resume_after_stop &&
             in_phase >= op.resume_delay_s) {
    command = connect::Command::Resume;
  }
  for (std::size_t i : faults_.started()) {
    if (faults_.faults()[i].kind != FaultKind::EmergencyStop) continue;
    command = connect::Command::EmergencyStop;
    event(t, "fault injected: emergency_stop (faults[" + std::to_string(i) + "])");
  }
  return command;
}

// The joints for one period under the controller's command, or passive when clamped (the
// hydraulics compliant, the arm follows the manifold); then the true poses recorded.
void ConnectionPlant::Impl::apply(double t, const ControllerCycle& c) {
  const connect::CycleOutput& out = c.status.procedure;
  if (out.phase != phase_) {
    phase_ = out.phase;
    phase_since_ = t;
  }
  ready_to_flange_ = out.ready_to_flange;
  deployed_ = c.status.deployed;
  const ManifoldSample truth = motion_.at(t);
  // Clamped, the coupler goes where the manifold takes it: passive in freewheel, and with the
  // drive engaged before the clamp opens (disconnecting), the joints' drive runs under its
  // command while the clamp holds them on the manifold.
  if (out.freewheel || out.clamp_closed) {
    const kin::IkResult ik = kin::inverse_kinematics(model_, truth.X_0m, truth.attitude);
    if (ik.ok()) {
      for (int j = 0; j < 4; ++j) angles_[j] = ik.physical().readings[kin::kActuatedJoints[j]];
    }
  }
  if (out.freewheel) {
    freewheel_ = true;
  } else {
    if (freewheel_) {  // the joints take over from the passive state
      joints_->reset(angles_);
      freewheel_ = false;
    }
    joints_->step(c.joints, te_);
    if (out.clamp_closed) {
      joints_->hold_at(angles_);
    } else {
      angles_ = joints_->angles_rad();
    }
  }
  recorder_.record(t, c, truth.X_0m, truth.attitude, angles_);
}

ControllerInput controller_input(double t_s, const PlantOutput& sensed) {
  ControllerInput input;
  input.t_s = t_s;
  input.total_station = sensed.total_station;
  input.imu = sensed.imu;
  input.encoders_rad = sensed.encoders_rad;
  input.command = sensed.command;
  return input;
}

ConnectionPlant::ConnectionPlant(const ConnectionScenario& scenario)
    : impl_(std::make_unique<Impl>(scenario)) {}
ConnectionPlant::~ConnectionPlant() = default;
PlantOutput ConnectionPlant::sense(double t_s) { return impl_->sense(t_s); }
void ConnectionPlant::apply(double t_s, const ControllerCycle& command) { impl_->apply(t_s, command); }
bool ConnectionPlant::finished() const noexcept {
  if (!impl_->deployed_ || impl_->phase_ != connect::Phase::Parked) return false;
  // Parked where the parking pose is (a controller restarted beside a deployed arm reports
  // parked too): every joint within the following-error limit of it.
  for (int j = 0; j < 4; ++j) {
    const double park = impl_->model_.parking[kin::kActuatedJoints[j]];
    if (std::fabs(impl_->angles_[j] - park) > kFollowingErrorLimitRad) return false;
  }
  return true;
}
ConnectionResult ConnectionPlant::finish() {
  ConnectionResult result = impl_->recorder_.finish();
  result.events = std::move(impl_->events_);
  return result;
}
const ManifoldMotion& ConnectionPlant::motion() const noexcept { return impl_->motion_; }
std::array<double, kArmActuatedJoints> ConnectionPlant::true_angles_rad() const noexcept {
  return impl_->angles_;
}

}  // namespace mla::sim
