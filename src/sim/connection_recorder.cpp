#include "mla/sim/connection_recorder.hpp"

#include "mla/kin/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mla::sim {

ConnectionRecorder::ConnectionRecorder(const ConnectionScenario& sc, const kin::ArmModel& arm)
    : model_(arm), te_(sc.controller_period_s), readings_(arm.parking) {
  result_.scenario = sc;
  result_.metrics.tolerance_m = arm.position_tolerance_m;
  result_.metrics.joints = sc.joints;
  if (arm.collision) {
    collision_.emplace(arm);
    installation_ = scenario_installation(sc, arm);
    result_.metrics.clearance.monitored = true;
  }
}

void ConnectionRecorder::record(double t, const ControllerCycle& c, const Eigen::Isometry3d& X_0m,
                                const kin::FlngAttitude& attitude,
                                const std::array<double, 4>& angles_rad) {
  const connect::CycleOutput& out = c.status.procedure;
  phase_ = out.phase;
  leaving_no_go_ = c.status.leaving_no_go;
  angles_ = angles_rad;
  // Clamped (freewheel, or the drive following the clamped arm), the clamp sets the angles.
  const bool clamped = out.freewheel || out.clamp_closed;
  if (!clamped) {
    ConnectionMetrics& m = result_.metrics;
    for (int j = 0; j < 4; ++j) {
      m.joint_tracking_err_max_rad[j] = std::max(m.joint_tracking_err_max_rad[j],
                                                 std::fabs(angles_[j] - c.joints.reference[j].p));
    }
  }
  readings_.theta_rad = 0.0;
  for (int j = 0; j < 4; ++j) readings_[kin::kActuatedJoints[j]] = angles_[j];
  const Eigen::Vector3d coupler = kin::forward_kinematics(model_, readings_, attitude).translation();
  record_errors(t, c, X_0m, coupler);
  record_clearance(t, X_0m, attitude, coupler);
  const Eigen::Vector3d rpy = kin::rpy_from_rotation(X_0m.rotation());
  result_.series.manifold_rpy.push_back({rpy.x(), rpy.y(), rpy.z()});
  result_.series.flng_rpy.push_back({attitude.roll_rad, attitude.pitch_rad, attitude.yaw_rad});
  for (int i = 0; i < 3; ++i) {
    result_.series.sensor_status[i].push_back(
        c.status.sensors_known ? static_cast<int>(c.status.sensors[i]) : -1);
  }
}

void ConnectionRecorder::record_errors(double t, const ControllerCycle& c, const Eigen::Isometry3d& X_0m,
                                       const Eigen::Vector3d& coupler) {
  const connect::CycleOutput& out = c.status.procedure;
  ConnectionMetrics& m = result_.metrics;
  ConnectionSeries& series = result_.series;
  const double d_now = c.status.target_distance_m;
  const Eigen::Vector3d target_true =
      kin::target_in_front_of_manifold(X_0m, d_now).translation();
  const double err = (coupler - target_true).norm();
  const double to_manifold = (coupler - X_0m.translation()).norm();
  PhaseStats& ps = m.phases[static_cast<int>(phase_)];
  ps.duration_s += te_;
  ++ps.samples;
  if (out.track_target && !out.stop) {
    ps.error_max_m = std::max(ps.error_max_m, err);
    sq_error_[static_cast<int>(phase_)] += err * err;
  }
  if (phase_ == connect::Phase::Pursuit || phase_ == connect::Phase::Approach) {
    m.pursuit_error_max_m = std::max(m.pursuit_error_max_m.value_or(0.0), err);
  }
  if (phase_ == connect::Phase::Clamped && !m.connected) {
    // The coupler-manifold distance when the clamp closed: the last cycle driven by the
    // generator (from this cycle on the arm follows the manifold passively).
    m.connected = true;
    m.coupler_error_at_clamp_m = last_to_manifold_;
  }
  last_to_manifold_ = to_manifold;
  series.t.push_back(t + te_);
  series.target_distance_m.push_back(d_now);
  series.coupler_error_m.push_back(err);
  series.manifold_distance_m.push_back(to_manifold);
  series.phase.push_back(static_cast<int>(phase_));
  series.alarm.push_back(static_cast<int>(out.alarm));
  series.alarm_cause.push_back(out.alarm == connect::Alarm::None ? -1
                                                                 : static_cast<int>(out.alarm_cause));
  for (int j = 0; j < 4; ++j) {
    series.q_target[j].push_back(c.status.q_target_rad[j]);
    // Clamped the arm has no reference of its own: the angle the clamp gives stands for it.
    series.q_ref[j].push_back(out.freewheel || out.clamp_closed ? angles_[j]
                                                                : c.joints.reference[j].p);
    series.q[j].push_back(angles_[j]);
  }
  series.clearance_estimate_m.push_back(c.status.clearance_estimate_m);
  series.clearance_stop_distance_m.push_back(c.status.clearance_stop_distance_m);
  series.clearance_closing_m.push_back(c.status.clearance_closing_m);
  series.coupler_p0.push_back({coupler.x(), coupler.y(), coupler.z()});
  const Eigen::Vector3d pm = X_0m.translation();
  series.manifold_p0.push_back({pm.x(), pm.y(), pm.z()});
}

// The true clearance of the cycle: the series, the phase's minimum, where the run's minimum was,
// and the coupler's depth in the no-go volume outside the connection phases.
void ConnectionRecorder::record_clearance(double t, const Eigen::Isometry3d& X_0m,
                                          const kin::FlngAttitude& attitude,
                                          const Eigen::Vector3d& coupler) {
  ConnectionSeries& series = result_.series;
  if (!collision_) {
    series.clearance_m.push_back(std::numeric_limits<double>::infinity());
    return;
  }
  const ClearanceReport r = evaluate(*collision_, installation_, readings_, attitude, X_0m);
  const char* what = nullptr;
  const double c = clearance_of_phase(r, phase_, leaving_no_go_, &what);
  series.clearance_m.push_back(c);
  ConnectionMetrics& m = result_.metrics;
  PhaseStats& ps = m.phases[static_cast<int>(phase_)];
  ps.clearance_min_m = std::min(ps.clearance_min_m, c);
  if (r.coupler_in_no_go && !connecting_phase(phase_) && !leaving_no_go_) {
    m.clearance.coupler_no_go_depth_max_m = std::max(m.clearance.coupler_no_go_depth_max_m, -r.coupler_no_go_m);
  }
  if (c < m.clearance.minimum_m) {
    ClearanceStats& cs = m.clearance;
    cs.minimum_m = c;
    cs.t_s = t + te_;
    cs.phase = phase_;
    cs.sample = series.t.size() - 1;
    if (what != nullptr) {
      cs.part = ArmPart::Coupler;
      cs.obstacle = what;
      cs.arm_point_0_m = coupler;
      cs.obstacle_point_0_m = X_0m.translation();
    } else {
      cs.part = r.minimum_part;
      cs.obstacle = to_string(r.minimum_obstacle);
      cs.arm_point_0_m = r.minimum_arm_point_0_m;
      cs.obstacle_point_0_m = r.minimum_obstacle_point_0_m;
    }
  }
}


ConnectionResult ConnectionRecorder::finish() {
  ConnectionMetrics& m = result_.metrics;
  for (int p = 0; p < connect::kPhaseCount; ++p) {
    PhaseStats& ps = m.phases[p];
    if (ps.samples > 0) ps.error_rms_m = std::sqrt(sq_error_[p] / static_cast<double>(ps.samples));
  }
  m.simulated_s = result_.series.t.empty() ? 0.0 : result_.series.t.back();
  m.final_phase = connect::to_string(phase_);
  if (!m.pursuit_error_max_m) {
    m.undefined_reasons["pursuit_error_max_m"] =
        "the arm never reached pursuit (the run ended in " + m.final_phase + ")";
  }
  if (!m.coupler_error_at_clamp_m) {
    m.undefined_reasons["coupler_error_at_clamp_m"] = "the coupler never clamped";
  }
  return std::move(result_);
}

// The plant's events first within a cycle: its faults and the operator's button come before
// the controller acts on them.
void merge_controller_log(ConnectionResult& result, ControllerLog&& log) {
  ConnectionMetrics& m = result.metrics;
  const ConnectionMetrics& c = log.metrics;
  m.stops = c.stops;
  m.refused_commands = c.refused_commands;
  m.ik_failures = c.ik_failures;
  m.fallbacks = c.fallbacks;
  m.limit_violations = c.limit_violations;
  m.generator_failures = c.generator_failures;
  m.outliers_rejected = c.outliers_rejected;
  m.following_error_stops = c.following_error_stops;
  m.alarms = c.alarms;
  for (int p = 0; p < connect::kPhaseCount; ++p) {
    m.phases[p].alarms = c.phases[p].alarms;
    m.phases[p].stops = c.phases[p].stops;
    m.phases[p].fallbacks = c.phases[p].fallbacks;
  }
  std::vector<ConnectionEvent>& events = result.events;
  events.insert(events.end(), std::make_move_iterator(log.events.begin()),
                std::make_move_iterator(log.events.end()));
  std::stable_sort(events.begin(), events.end(),
                   [](const ConnectionEvent& a, const ConnectionEvent& b) { return a.t_s < b.t_s; });
}

}  // namespace mla::sim
