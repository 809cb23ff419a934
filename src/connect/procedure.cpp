#include "mla/connect/procedure.hpp"

#include <algorithm>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>
#include <string>

#include "mla/otg/generator.hpp"

namespace mla::connect {
namespace {

bool moving(Phase p) noexcept {
  return p == Phase::Deploying || p == Phase::Pursuit || p == Phase::Approach ||
         p == Phase::Flanging || p == Phase::Disconnecting || p == Phase::Returning;
}

bool tracking(Phase p) noexcept {
  return p == Phase::Deploying || p == Phase::Pursuit || p == Phase::Approach ||
         p == Phase::Flanging || p == Phase::Disconnecting;
}

}  // namespace

bool phase_from_string(const char* name, Phase& phase) noexcept {
  if (name == nullptr) return false;
  for (int i = 0; i < kPhaseCount; ++i) {
    const auto p = static_cast<Phase>(i);
    if (std::strcmp(name, to_string(p)) == 0) {
      phase = p;
      return true;
    }
  }
  return false;
}

const char* to_string(Sensor sensor) noexcept {
  switch (sensor) {
    case Sensor::TotalStation: return "total_station";
    case Sensor::Imu: return "imu";
    case Sensor::Encoders: return "encoders";
    case Sensor::Auxiliary: return "auxiliary";
  }
  return "?";
}

const char* to_string(AlarmCause cause) noexcept {
  switch (cause) {
    case AlarmCause::CouplerError: return "coupler_error";
    case AlarmCause::RelativeSpeed: return "relative_speed";
    case AlarmCause::JointMargin: return "joint_margin";
    case AlarmCause::TotalStation: return "total_station";
    case AlarmCause::Imu: return "imu";
    case AlarmCause::Encoders: return "encoders";
    case AlarmCause::AuxiliarySensor: return "auxiliary_sensor";
    case AlarmCause::PhaseTimeout: return "phase_timeout";
    case AlarmCause::ClampTolerance: return "clamp_tolerance";
    case AlarmCause::EmergencyStop: return "emergency_stop";
    case AlarmCause::DriveFault: return "drive_fault";
    case AlarmCause::Clearance: return "clearance";
  }
  return "?";
}

const char* to_string(Phase phase) noexcept {
  switch (phase) {
    case Phase::Parked: return "parked";
    case Phase::Deploying: return "deploying";
    case Phase::Pursuit: return "pursuit";
    case Phase::Approach: return "approach";
    case Phase::Flanging: return "flanging";
    case Phase::Clamped: return "clamped";
    case Phase::Disconnecting: return "disconnecting";
    case Phase::Returning: return "returning";
    case Phase::Stopping: return "stopping";
    case Phase::Stopped: return "stopped";
  }
  return "?";
}

const char* to_string(Command command) noexcept {
  switch (command) {
    case Command::None: return "none";
    case Command::Deploy: return "deploy";
    case Command::Approach: return "approach";
    case Command::Retreat: return "retreat";
    case Command::Flange: return "flange";
    case Command::Disconnect: return "disconnect";
    case Command::Park: return "park";
    case Command::EmergencyStop: return "emergency-stop";
    case Command::Resume: return "resume";
    case Command::Stop: return "stop";
  }
  return "?";
}

const char* to_string(Alarm alarm) noexcept {
  switch (alarm) {
    case Alarm::None: return "none";
    case Alarm::Warning: return "warning";
    case Alarm::Stop: return "stop";
    case Alarm::EmergencyRelease: return "emergency-release";
  }
  return "?";
}

const char* to_string(SensorStatus status) noexcept {
  switch (status) {
    case SensorStatus::Ok: return "ok";
    case SensorStatus::Stale: return "stale";
    case SensorStatus::Missing: return "missing";
    case SensorStatus::Outlier: return "outlier";
  }
  return "?";
}

void ProcedureOptions::validate() const {
  auto positive = [](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(std::string("procedure option ") + field + " = " +
                                  std::to_string(v) + ": must be positive");
    }
  };
  positive("pursuit_distance_m", pursuit_distance_m);
  if (!std::isfinite(final_distance_m) || final_distance_m < 0.0 ||
      final_distance_m >= pursuit_distance_m) {
    throw std::invalid_argument("procedure option final_distance_m = " +
                                std::to_string(final_distance_m) +
                                ": must be in [0, pursuit_distance_m)");
  }
  if (const otg::Status s = otg::validate(distance_limits); !s.ok()) {
    throw std::invalid_argument("procedure option distance_limits: " + otg::describe(s));
  }
  positive("reached_tolerance_m", reached_tolerance_m);
  if (!(reached_hold_s >= 0.0)) throw std::invalid_argument("procedure option reached_hold_s must be >= 0");
  positive("clamp_tolerance_m", clamp_tolerance_m);
  if (!(unclamp_time_s >= 0.0)) throw std::invalid_argument("procedure option unclamp_time_s must be >= 0");
  positive("error_warning_m", error_warning_m);
  positive("clearance_stop_m", clearance_stop_m);
  if (!(clearance_warning_m > clearance_stop_m) || !std::isfinite(clearance_warning_m)) {
    throw std::invalid_argument("procedure option clearance_warning_m = " +
                                std::to_string(clearance_warning_m) +
                                ": must exceed clearance_stop_m");
  }
  positive("speed_warning_m_s", speed_warning_m_s);
  positive("joint_margin_warning_rad", joint_margin_warning_rad);
  if (!(error_stop_m > error_warning_m)) {
    throw std::invalid_argument("procedure option error_stop_m = " + std::to_string(error_stop_m) +
                                ": must exceed error_warning_m");
  }
  if (!(speed_stop_m_s > speed_warning_m_s)) {
    throw std::invalid_argument("procedure option speed_stop_m_s = " +
                                std::to_string(speed_stop_m_s) + ": must exceed speed_warning_m_s");
  }
  if (!(joint_margin_stop_rad < joint_margin_warning_rad) || !(joint_margin_stop_rad > 0.0) ||
      !(joint_margin_release_rad > 0.0)) {
    throw std::invalid_argument("procedure option joint_margin_stop_rad = " +
                                std::to_string(joint_margin_stop_rad) +
                                ": must be positive and below joint_margin_warning_rad");
  }
  const std::pair<const char*, double> phase_timeouts[] = {
      {"deploying_s", timeouts.deploying_s},   {"approach_s", timeouts.approach_s},
      {"flanging_s", timeouts.flanging_s},     {"disconnecting_s", timeouts.disconnecting_s},
      {"returning_s", timeouts.returning_s},   {"stopping_s", timeouts.stopping_s}};
  for (const auto& [field, v] : phase_timeouts) {
    if (!(v > 0.0)) {  // +inf (no timeout) is allowed, NaN is not
      throw std::invalid_argument(std::string("procedure option timeouts.") + field + " = " +
                                  std::to_string(v) + ": must be positive (inf: none)");
    }
  }
}

Procedure::Procedure(const ProcedureOptions& options) : options_(options) {
  options_.validate();
  distance_ = {options_.pursuit_distance_m, 0.0, 0.0};
  distance_target_ = distance_.p;
  distance_trajectory_.reset(distance_);
  distance_trajectory_.finish(distance_.p, {});
}

bool Procedure::allowed(Command command) const noexcept { return *refusal(command) == '\0'; }

const char* Procedure::refusal(Command command) const noexcept {
  const Phase p = phase_;
  switch (command) {
    case Command::None: return "";
    case Command::Deploy:
      return p == Phase::Parked ? "" : "deploy is allowed only when parked";
    case Command::Approach:
      return p == Phase::Pursuit ? "" : "approach is allowed only in pursuit";
    case Command::Retreat:
      return p == Phase::Approach ? "" : "retreat is allowed only during the approach";
    case Command::Flange:
      if (p != Phase::Approach) return "flange is allowed only at the end of the approach";
      return distance_target_ == options_.final_distance_m &&
                     std::fabs(distance_.p - options_.final_distance_m) <= 1e-9 &&
                     distance_.v == 0.0
                 ? ""
                 : "flange refused: the approach has not reached its final distance yet";
    case Command::Disconnect:
      return p == Phase::Clamped ? "" : "disconnect is allowed only when clamped";
    case Command::Park:
      return p == Phase::Deploying || p == Phase::Pursuit || p == Phase::Approach ||
                     p == Phase::Stopped
                 ? ""
                 : "park is allowed in deploying, pursuit, approach or stopped (disconnect "
                   "first when clamped)";
    case Command::EmergencyStop:
      return moving(p) || p == Phase::Clamped ? "" : "nothing to stop: the arm is not moving";
    case Command::Resume:
      return p == Phase::Stopped ? "" : "resume is allowed only after a stop";
    case Command::Stop:
      if (clamp_closed_) {
        return "stop refused: clamped, the arm follows the manifold (disconnect, or the emergency "
               "stop for the emergency release)";
      }
      return moving(p) ? "" : "nothing to stop: the arm is not moving";
  }
  return "unknown command";
}

void Procedure::enter(Phase phase, double time_s, const char* reason) noexcept {
  // While the clamp is closed (the disconnection's opening), a stop would hold the drive
  // against the manifold that carries the arm: the arm goes back to freewheel instead, clamped,
  // and the disconnection is over (the alarm that asked for the stop stays raised).
  if (phase == Phase::Stopping && clamp_closed_) {
    phase = Phase::Clamped;
    reason = "stop while the clamp is closed: back to freewheel, clamped";
  }
  phase_ = phase;
  phase_start_s_ = time_s;
  reached_since_s_ = -1.0;
  last_reason_ = reason;
}

// A retreat moves the arm by itself: only when allowed (clearance_retreats), never after the
// operator's emergency stop or a drive failure, nor on a sensor that is not ok.
bool Procedure::may_retreat(const CycleInput& in) const noexcept {
  bool sensors_ok = true;
  for (const SensorStatus s : in.sensors) sensors_ok = sensors_ok && s == SensorStatus::Ok;
  return options_.clearance_retreats && !motion_locked_ && sensors_ok;
}

void Procedure::raise(CycleOutput& out, AlarmCause cause, Alarm level, double value,
                      double threshold) const noexcept {
  AlarmCondition& c = out.alarms[static_cast<std::size_t>(cause)];
  if (static_cast<int>(level) > static_cast<int>(c.level)) c = {level, value, threshold};
}

double Procedure::phase_timeout(Phase phase) const noexcept {
  const ProcedureOptions::Timeouts& to = options_.timeouts;
  switch (phase) {
    case Phase::Deploying: return to.deploying_s;
    case Phase::Approach: return to.approach_s;
    case Phase::Flanging: return to.flanging_s;
    case Phase::Disconnecting: return to.disconnecting_s;
    case Phase::Returning: return to.returning_s;
    case Phase::Stopping: return to.stopping_s;
    default: return std::numeric_limits<double>::infinity();
  }
}

void Procedure::drive_distance_to(double target) noexcept {
  if (target == distance_target_) return;
  distance_target_ = target;
  otg::Trajectory next;
  if (otg::generate_time_optimal(distance_, target, options_.distance_limits, next).ok()) {
    distance_trajectory_ = next;
    distance_t0_ = last_time_s_;
  }
}

void Procedure::advance_distance(double time_s) noexcept {
  const otg::Sample s = distance_trajectory_.at(time_s - distance_t0_);
  distance_ = {s.p, s.v, s.a};
}

CycleOutput Procedure::update(const CycleInput& in) noexcept {
  CycleOutput out;
  const double t = in.time_s;
  advance_distance(t);
  last_time_s_ = t;

  // 1. The operator's command.
  if (in.command != Command::None) {
    const char* why = refusal(in.command);
    if (*why != '\0') {
      out.command_refused = true;
      out.reason = why;
    } else {
      // Latched until the operator's next command: nothing moves the arm by itself after it.
      motion_locked_ = in.command == Command::EmergencyStop;
      switch (in.command) {
        case Command::Deploy:
        case Command::Resume:
          enter(Phase::Deploying, t, in.command == Command::Deploy ? "deploy command" : "resume command");
          drive_distance_to(options_.pursuit_distance_m);
          break;
        case Command::Approach:
          enter(Phase::Approach, t, "approach command");
          drive_distance_to(options_.final_distance_m);
          break;
        case Command::Retreat:
          enter(Phase::Pursuit, t, "retreat command");
          drive_distance_to(options_.pursuit_distance_m);
          break;
        case Command::Flange:
          enter(Phase::Flanging, t, "flange command");
          drive_distance_to(0.0);
          break;
        case Command::Disconnect:
          enter(Phase::Disconnecting, t, "disconnect command");
          break;
        case Command::Park:
          enter(Phase::Returning, t, "park command");
          break;
        case Command::EmergencyStop:
          if (clamp_closed_) {
            release_request_ = true;
            clamp_closed_ = false;
            raise(out, AlarmCause::EmergencyStop, Alarm::EmergencyRelease, 0.0, 0.0);
          } else {
            raise(out, AlarmCause::EmergencyStop, Alarm::Stop, 0.0, 0.0);
          }
          enter(Phase::Stopping, t, "emergency stop command");
          break;
        case Command::Stop:
          enter(Phase::Stopping, t, "stop command");
          break;
        case Command::None: break;
      }
    }
  }

  // 2. Sensor watchdogs: a bad stream while tracking the manifold stops the arm (controlled,
  //    jerk-limited) rather than letting it move toward a stale target. The value of the alarm
  //    is the stream's SensorStatus.
  const bool needs_manifold = tracking(phase_);
  for (std::size_t i = 0; i < in.sensors.size(); ++i) {
    if (in.sensors[i] == SensorStatus::Ok) continue;
    const auto cause = static_cast<AlarmCause>(static_cast<int>(AlarmCause::TotalStation) +
                                               static_cast<int>(i));
    const double status = static_cast<double>(in.sensors[i]);
    if (needs_manifold || (phase_ == Phase::Returning && i >= 2)) {
      raise(out, cause, Alarm::Stop, status, 0.0);
      enter(Phase::Stopping, t, "sensor watchdog: a stream is stale, missing or an outlier");
    } else if (phase_ == Phase::Clamped) {
      raise(out, cause, Alarm::Warning, status, 0.0);
    }
  }
  //    A failed joint drive has already begun its own stop; the procedure follows it.
  if (in.drive_fault) {
    motion_locked_ = true;  // a failed drive moves only on the operator's command
    raise(out, AlarmCause::DriveFault, Alarm::Stop, 1.0, 0.0);
    if (moving(phase_)) enter(Phase::Stopping, t, "joint drive failure: controlled stop");
  }

  // 3. Operating envelope, staged.
  const ProcedureOptions& o = options_;
  if (tracking(phase_)) {
    bool stop = false, retreat = false;
    auto stage = [&](AlarmCause cause, bool stop_level, bool warning_level, double value,
                     double stop_threshold, double warning_threshold) {
      if (stop_level) {
        raise(out, cause, Alarm::Stop, value, stop_threshold);
        stop = true;
      } else if (warning_level) {
        raise(out, cause, Alarm::Warning, value, warning_threshold);
      }
    };
    if (phase_ == Phase::Approach || phase_ == Phase::Flanging) {
      const double e = in.coupler_error_m, v = in.relative_speed_m_s;
      stage(AlarmCause::CouplerError, e >= o.error_stop_m, e >= o.error_warning_m, e,
            o.error_stop_m, o.error_warning_m);
      stage(AlarmCause::RelativeSpeed, v >= o.speed_stop_m_s, v >= o.speed_warning_m_s, v,
            o.speed_stop_m_s, o.speed_warning_m_s);
    }
    const double m = in.joint_margin_rad;
    stage(AlarmCause::JointMargin, m <= o.joint_margin_stop_rad, m <= o.joint_margin_warning_rad,
          m, o.joint_margin_stop_rad, o.joint_margin_warning_rad);
    const double c = in.clearance_m;
    const double closing = o.clearance_conservative
                               ? std::max(in.clearance_closing_m, in.clearance_stop_distance_m)
                               : in.clearance_closing_m;
    const bool act = c <= closing + o.clearance_stop_m;
    if (act && o.clearance_stops) {
      raise(out, AlarmCause::Clearance, Alarm::Stop, c, closing + o.clearance_stop_m);
      const bool stop_ends_clear = c - in.clearance_stop_distance_m > o.clearance_stop_m;
      if (!stop_ends_clear && !o.clearance_conservative && may_retreat(in)) {
        retreat = true;
      } else {
        stop = true;
      }
    } else if (c <= closing + o.clearance_warning_m) {
      raise(out, AlarmCause::Clearance, Alarm::Warning, c,
            act ? closing + o.clearance_stop_m : closing + o.clearance_warning_m);
    }
    if (retreat) {
      enter(Phase::Returning, t, "retreat: the clearance closes and no stop would end clear");
    } else if (stop) {
      enter(Phase::Stopping, t, "operating envelope: stop level reached");
    }
  } else if (phase_ == Phase::Returning) {
    // The return goes away from the LNGC (it is also the retreat): the clearance warns only.
    const double c = in.clearance_m, reach = in.clearance_stop_distance_m;
    if (c <= reach + o.clearance_warning_m) {
      raise(out, AlarmCause::Clearance, Alarm::Warning, c, reach + o.clearance_warning_m);
    }
  } else if (phase_ == Phase::Clamped) {
    const double m = in.joint_margin_rad;
    if (m <= o.joint_margin_release_rad) {
      raise(out, AlarmCause::JointMargin, Alarm::EmergencyRelease, m, o.joint_margin_release_rad);
      release_request_ = true;
      clamp_closed_ = false;
      enter(Phase::Stopping, t, "operating envelope: joint at its range while clamped: release");
    } else if (m <= o.joint_margin_warning_rad) {
      raise(out, AlarmCause::JointMargin, Alarm::Warning, m, o.joint_margin_warning_rad);
    }
  }

  // 4. Automatic transitions.
  switch (phase_) {
    case Phase::Deploying:
      if (in.coupler_error_m <= options_.reached_tolerance_m) {
        if (reached_since_s_ < 0.0) reached_since_s_ = t;
        if (t - reached_since_s_ >= options_.reached_hold_s) enter(Phase::Pursuit, t, "target reached");
      } else {
        reached_since_s_ = -1.0;
      }
      break;
    case Phase::Flanging:
      if (distance_.p <= 1e-12 && distance_.v == 0.0) {
        if (in.coupler_error_m <= options_.clamp_tolerance_m) {
          clamp_closed_ = true;
          enter(Phase::Clamped, t, "coupler on the manifold: clamped, freewheel");
        } else {
          raise(out, AlarmCause::ClampTolerance, Alarm::Stop, in.coupler_error_m,
                options_.clamp_tolerance_m);
          enter(Phase::Approach, t, "coupler out of tolerance at the clamp: back to the approach");
          drive_distance_to(options_.final_distance_m);
        }
      }
      break;
    case Phase::Disconnecting:
      if (t - phase_start_s_ >= options_.unclamp_time_s) {
        clamp_closed_ = false;
        drive_distance_to(options_.pursuit_distance_m);
        if (distance_.p >= options_.pursuit_distance_m - 1e-12 && distance_.v == 0.0) {
          enter(Phase::Returning, t, "disconnected: returning to park");
        }
      }
      break;
    case Phase::Returning:
      if (in.at_park) enter(Phase::Parked, t, "parked");
      break;
    case Phase::Stopping:
      if (in.joints_at_rest) enter(Phase::Stopped, t, "stopped");
      break;
    case Phase::Stopped:
      // The vessels keep moving: a manifold coming at the stopped arm makes it retreat to the
      // parking pose (away from the LNGC) rather than wait to be hit. Not after the
      // operator's emergency stop or a drive failure (no motion without a new command), nor on
      // a stale or missing sensor (the retreat's path follows the measured manifold): then it
      // warns.
      {
        const double reach = std::max(in.clearance_stop_distance_m, in.clearance_closing_m);
        if (in.clearance_m <= reach + o.clearance_stop_m) {
          raise(out, AlarmCause::Clearance, Alarm::Warning, in.clearance_m,
                reach + o.clearance_stop_m);
          if (may_retreat(in)) {
            enter(Phase::Returning, t, "retreat: the manifold approaches the stopped arm");
          }
        }
      }
      break;
    default: break;
  }

  // 5. Phase timeouts: a phase that should end by itself and does not stops the arm (the
  //    approach only until it is ready: then it waits for the operator's flange command).
  const double in_phase = t - phase_start_s_;
  const double timeout = phase_timeout(phase_);
  const bool waiting_for_operator = phase_ == Phase::Approach && allowed(Command::Flange);
  if (in_phase > timeout && !waiting_for_operator) {
    raise(out, AlarmCause::PhaseTimeout, Alarm::Stop, in_phase, timeout);
    if (phase_ != Phase::Stopping) {
      const char* why = "phase timeout: the phase did not end in time";
      switch (phase_) {
        case Phase::Deploying: why = "phase timeout: the deployment did not reach the target"; break;
        case Phase::Approach: why = "phase timeout: the approach did not get ready to flange"; break;
        case Phase::Flanging: why = "phase timeout: the flanging did not clamp"; break;
        case Phase::Disconnecting: why = "phase timeout: the disconnection did not end"; break;
        case Phase::Returning: why = "phase timeout: the return did not reach the parking pose"; break;
        default: break;
      }
      enter(Phase::Stopping, t, why);
    }
  }

  out.phase = phase_;
  out.target_distance_m = distance_.p;
  // Disconnecting, the drive follows the target at d_p = 0 while the clamp opens: the joints
  // already move with the manifold when it lets go (taking over from freewheel at the opening,
  // the joints' response lag let the manifold come into the coupler).
  out.track_target = tracking(phase_);
  out.freewheel = phase_ == Phase::Clamped;
  out.go_to_park = phase_ == Phase::Returning;
  out.stop = phase_ == Phase::Stopping || phase_ == Phase::Stopped;
  out.clamp_closed = clamp_closed_;
  out.release_request = release_request_;
  out.ready_to_flange = phase_ == Phase::Approach && allowed(Command::Flange);
  // The alarm of the cycle: the worst level, and its cause (the first of that level).
  for (int c = 0; c < kAlarmCauseCount; ++c) {
    if (static_cast<int>(out.alarms[c].level) > static_cast<int>(out.alarm)) {
      out.alarm = out.alarms[c].level;
      out.alarm_cause = static_cast<AlarmCause>(c);
    }
  }
  if (!out.command_refused) out.reason = last_reason_;
  return out;
}

SensorStatus SensorWatchdog::measure(double t, const std::array<double, 3>& value) noexcept {
  for (double v : value) {
    if (!std::isfinite(v)) {
      ++outliers_;
      last_was_outlier_ = true;
      return SensorStatus::Outlier;
    }
  }
  // After a gap longer than the timeout, or three outliers in a row that agree with each
  // other (the object really moved), the track restarts from this sample.
  if (count_ > 0 && (t - t_last_ > timeout_s_ || consecutive_outliers_ >= 3)) count_ = 0;
  if (count_ >= 2 && t > t_last_) {
    // Linear extrapolation of the two previous good samples.
    const double k = (t - t_last_) / std::max(t_last_ - t_prev_, 1e-9);
    double jump2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double predicted = last_[i] + k * (last_[i] - prev_[i]);
      jump2 += (value[i] - predicted) * (value[i] - predicted);
    }
    if (std::sqrt(jump2) > outlier_m_) {
      ++outliers_;
      ++consecutive_outliers_;
      last_was_outlier_ = true;
      return SensorStatus::Outlier;
    }
  }
  consecutive_outliers_ = 0;
  prev_ = last_;
  t_prev_ = t_last_;
  last_ = value;
  t_last_ = t;
  ++count_;
  last_was_outlier_ = false;
  return SensorStatus::Ok;
}

SensorStatus SensorWatchdog::status(double t) const noexcept {
  if (count_ == 0) return SensorStatus::Missing;
  if (t - t_last_ > timeout_s_) return SensorStatus::Stale;
  return last_was_outlier_ ? SensorStatus::Outlier : SensorStatus::Ok;
}

}  // namespace mla::connect
