// The automatic connection procedure (thesis Sec. 1.3.1, 5.3): a state machine driven by the
// operator's commands and by the state of the arm and of the manifold.
//
//   parked --Deploy--> deploying --(coupler at P_t)--> pursuit --Approach--> approach
//   approach --(d_p at its final value)--> ready; --Flange--> flanging --(d_p = 0, in
//   tolerance)--> clamped (freewheel) --Disconnect--> disconnecting (the drive engaged on the
//   manifold while the clamp opens, then d_p back up) --(back at d_p)--> returning --(at the
//   parking pose)--> parked
//
// Safety: EmergencyStop from any moving phase gives a jerk-limited stop (stopping -> stopped);
// with the clamp closed it requests the emergency release of the coupler; any other stop while
// the clamp is closed (the disconnection's opening) returns the arm to freewheel, clamped. Stop, the operator's ordinary
// stop, gives the same jerk-limited stop without an alarm. The operating-envelope
// monitor raises staged alarms (warning, stop, emergency release request) on the coupler
// error, the coupler-manifold relative speed and the joint margins; the sensor watchdogs
// (stale, missing or outlier data) lead to a controlled stop, never to motion toward a stale
// target; a phase that should end by itself and lasts beyond its timeout, or a failure of the
// joint drive, stops the arm too. Every alarm names its cause, its value and its threshold
// (CycleOutput::alarms). A command not allowed in a phase is refused with a reason.
//
// The target distance d_p (eq. 1.1) is driven by a jerk-limited 1-axis generator (mla::otg),
// so the approach and the flanging close it smoothly. Real-time safe: no allocation, noexcept.
#pragma once

#include <array>
#include <limits>
#include <cstdint>

#include "mla/otg/trajectory.hpp"
#include "mla/otg/types.hpp"

namespace mla::connect {

enum class Phase : int {
  Parked = 0,
  Deploying,
  Pursuit,
  Approach,
  Flanging,
  Clamped,
  Disconnecting,
  Returning,
  Stopping,
  Stopped,
};
inline constexpr int kPhaseCount = 10;
[[nodiscard]] const char* to_string(Phase phase) noexcept;
// The phase named `name` (as to_string gives it); false when no phase has that name.
[[nodiscard]] bool phase_from_string(const char* name, Phase& phase) noexcept;

enum class Command : int {
  None = 0,
  Deploy,         // parked -> deploying
  Approach,       // pursuit -> approach (d_p down to its final value)
  Retreat,        // approach -> pursuit (d_p back up)
  Flange,         // approach (ready) -> flanging (d_p down to 0, then clamp)
  Disconnect,     // clamped -> disconnecting
  Park,           // deploying / pursuit / approach / stopped -> returning
  EmergencyStop,  // any moving phase -> stopping; clamped: emergency release request
  Resume,         // stopped -> deploying (towards the target again)
  Stop,           // the operator's stop: any moving phase -> stopping (jerk-limited), no alarm
                  // and no release (refused when clamped: disconnect, or the emergency stop)
};
[[nodiscard]] const char* to_string(Command command) noexcept;

enum class Alarm : int { None = 0, Warning = 1, Stop = 2, EmergencyRelease = 3 };
[[nodiscard]] const char* to_string(Alarm alarm) noexcept;

// Health of a sensor stream (SensorWatchdog).
enum class SensorStatus : int { Ok = 0, Stale, Missing, Outlier };
[[nodiscard]] const char* to_string(SensorStatus status) noexcept;

// The sensor streams of CycleInput::sensors, in order.
inline constexpr int kSensorCount = 4;
enum class Sensor : int { TotalStation = 0, Imu, Encoders, Auxiliary };
[[nodiscard]] const char* to_string(Sensor sensor) noexcept;  // "total_station", ...

// What raised an alarm. Values and thresholds (AlarmCondition) are in the cause's unit.
enum class AlarmCause : int {
  CouplerError = 0,   // ||X_c - X_t|| [m] (approach, flanging)
  RelativeSpeed,      // coupler-manifold relative speed [m/s] (approach, flanging)
  JointMargin,        // smallest distance of a joint to its range end [rad] (below threshold)
  TotalStation,       // a sensor stream not ok (the value is its SensorStatus)
  Imu,
  Encoders,
  AuxiliarySensor,
  PhaseTimeout,       // time in the phase [s] beyond its timeout (ProcedureOptions::timeouts)
  ClampTolerance,     // coupler error [m] above clamp_tolerance_m when the flanging ended
  EmergencyStop,      // the emergency-stop command
  DriveFault,         // the joint drive reported a failure (CycleInput::drive_fault)
  Clearance,          // arm-to-surroundings clearance [m] (CycleInput::clearance_m) within
                      // the stop distance plus a margin
};
inline constexpr int kAlarmCauseCount = 12;
[[nodiscard]] const char* to_string(AlarmCause cause) noexcept;  // "coupler_error", ...

// One cause's state in a cycle: its level (None: not raised), the measured value and the
// threshold it crossed (the one of that level).
struct AlarmCondition {
  Alarm level = Alarm::None;
  double value = 0.0;
  double threshold = 0.0;
};

struct ProcedureOptions {
  double pursuit_distance_m = 1.0;  // d_p during deployment and pursuit
  double final_distance_m = 0.03;   // d_p at the end of the approach (30 mm full scale)
  otg::Limits distance_limits{0.1, 0.05, 0.05, 0.1};  // jerk-limited d_p (m/s, m/s^2, m/s^3)
  double reached_tolerance_m = 0.05;  // deploying -> pursuit when the coupler error is below
  double reached_hold_s = 2.0;        // ... for this long
  double clamp_tolerance_m = 0.10;    // clamping only with the coupler error below (tolerance)
  double unclamp_time_s = 5.0;        // disconnecting: time to open the coupler (the drive
                                      // follows the manifold meanwhile)
  // Operating envelope (staged): warning and stop levels of the coupler error (approach,
  // flanging), of the coupler-manifold relative speed, and of the joint margin (distance to
  // the nearest joint range end); the release level of the joint margin when clamped.
  double error_warning_m = 0.05, error_stop_m = 0.10;
  double speed_warning_m_s = 0.5, speed_stop_m_s = 1.0;
  double joint_margin_warning_rad = 0.05, joint_margin_stop_rad = 0.02;
  double joint_margin_release_rad = 0.01;
  // Clearance between the arm and its surroundings (staged), on the arm's motion relative to
  // them: a warning when the clearance is within clearance_warning_m of what the present
  // closing would use up over a stop's time (CycleInput::clearance_closing_m), the stop level
  // within clearance_stop_m of it. At the stop level the monitor acts (clearance_stops): it
  // stops the arm when the stop itself ends clear (CycleInput::clearance_stop_distance_m
  // within the clearance less clearance_stop_m), and otherwise retreats it to the parking
  // pose at once (clearance_retreats): near a moving manifold a stopped arm no longer follows
  // it, and the manifold's own motion would reach it. A stopped arm whose clearance comes
  // within the stop level (the manifold coming at it) retreats too. Retreats never follow the
  // operator's emergency stop or a drive failure, nor a stale sensor (the path follows the
  // measured manifold): then the arm stops (or stays stopped) and the alarm warns.
  double clearance_warning_m = 0.3, clearance_stop_m = 0.1;
  bool clearance_stops = true;
  bool clearance_retreats = true;
  // For a sea faster than the joints: the stop level is the larger of the closing and the stop
  // distance, and it stops the arm (a stopped arm still retreats when the manifold comes at it):
  // it acts earlier, far from the manifold, rather than let an arm that cannot follow come
  // near it (scenario key procedure.clearance_monitor: conservative).
  bool clearance_conservative = false;
  // Longest time in each phase that ends by itself [s] (+inf: none). Beyond it the procedure
  // raises a stop alarm (AlarmCause::PhaseTimeout) and stops the arm: a deployment that never
  // reaches its target, an approach that never gets ready, a return that never arrives.
  // Pursuit, clamped and stopped wait for the operator and have none.
  struct Timeouts {
    double deploying_s = 300.0;      // from the deploy command to the target reached
    double approach_s = 300.0;       // from the approach command to ready to flange
    double flanging_s = 120.0;       // from the flange command to the clamp
    double disconnecting_s = 300.0;  // from the disconnect command to the return
    double returning_s = 600.0;      // from the park command to parked
    double stopping_s = 60.0;        // from the stop to rest (only an alarm: nothing stops harder)
  } timeouts;
  void validate() const;  // throws std::invalid_argument naming the field
};

// What the rest of the system reports each cycle.
struct CycleInput {
  double time_s = 0.0;
  Command command = Command::None;
  double coupler_error_m = 0.0;        // ||X_c - X_t|| with X_t at the current d_p
  double relative_speed_m_s = 0.0;     // speed of the coupler relative to the manifold
  double joint_margin_rad = 1.0;       // smallest distance of a joint to its range end
  bool joints_at_rest = false;         // every joint reference at rest
  bool at_park = false;                // the joints at the parking pose (returning)
  std::array<SensorStatus, kSensorCount> sensors{};  // indexed by Sensor
  bool drive_fault = false;            // the joint drive failed this cycle (it stops itself)
  // The smallest distance between the arm and what it must not touch in this phase [m]
  // (+inf: not monitored); how much of it a stop begun now uses up before it is over [m] (the
  // braking arm against the obstacles' motion over the stop; held, over the time a retreat
  // needs to move the arm); and how much of it the present closing would use up over that
  // time [m] (the clearance's rate of decrease held: the arm's motion relative to them).
  double clearance_m = std::numeric_limits<double>::infinity();
  double clearance_stop_distance_m = 0.0;
  double clearance_closing_m = 0.0;
};

// What the procedure decides each cycle.
struct CycleOutput {
  Phase phase = Phase::Parked;
  double target_distance_m = 0.0;  // d_p of eq. 1.1 to use now
  bool track_target = false;       // joints follow IK(P_t) (deploying ... flanging, disconnecting)
  bool go_to_park = false;         // joints go to the parking pose (returning)
  bool stop = false;               // jerk-limited stop of every joint (stopping, stopped)
  bool freewheel = false;          // hydraulics compliant: the arm follows the manifold
  bool clamp_closed = false;
  bool release_request = false;    // emergency release of the coupler requested
  bool ready_to_flange = false;    // approach finished (d_p at its final value)
  Alarm alarm = Alarm::None;         // the worst level of `alarms`
  AlarmCause alarm_cause = AlarmCause::CouplerError;  // the cause of `alarm` (when not None)
  std::array<AlarmCondition, kAlarmCauseCount> alarms{};  // every cause, indexed by AlarmCause
  bool command_refused = false;
  const char* reason = "";         // why a command was refused, or why the phase changed
};

class Procedure {
 public:
  explicit Procedure(const ProcedureOptions& options);  // validates

  // One cycle: applies the command if allowed, the automatic transitions, the envelope and
  // watchdog rules, and advances d_p. Deterministic.
  [[nodiscard]] CycleOutput update(const CycleInput& input) noexcept;

  [[nodiscard]] Phase phase() const noexcept { return phase_; }
  [[nodiscard]] bool allowed(Command command) const noexcept;
  // Why `command` is refused in the current phase ("" when allowed).
  [[nodiscard]] const char* refusal(Command command) const noexcept;
  [[nodiscard]] double target_distance() const noexcept { return distance_.p; }
  // The planned d_p at a later time t [s] (its jerk-limited trajectory; the current plan).
  [[nodiscard]] double target_distance_at(double t_s) const noexcept {
    return distance_trajectory_.at(t_s - distance_t0_).p;
  }
  [[nodiscard]] const ProcedureOptions& options() const noexcept { return options_; }

 private:
  void enter(Phase phase, double time_s, const char* reason) noexcept;
  void drive_distance_to(double target) noexcept;
  void advance_distance(double time_s) noexcept;
  void raise(CycleOutput& out, AlarmCause cause, Alarm level, double value,
             double threshold) const noexcept;
  [[nodiscard]] bool may_retreat(const CycleInput& in) const noexcept;
  [[nodiscard]] double phase_timeout(Phase phase) const noexcept;

  ProcedureOptions options_;
  Phase phase_ = Phase::Parked;
  double phase_start_s_ = 0.0;
  double reached_since_s_ = -1.0;
  double last_time_s_ = 0.0;
  bool clamp_closed_ = false;
  bool release_request_ = false;
  // The operator's e-stop or a drive failure, until the operator's next accepted command.
  bool motion_locked_ = false;
  // d_p as a jerk-limited 1-axis motion.
  otg::State distance_{};
  double distance_target_ = 0.0;
  otg::Trajectory distance_trajectory_;
  double distance_t0_ = 0.0;
  const char* last_reason_ = "";
};

// Watches one sensor stream: a sample is stale when the stream has not updated for
// `timeout_s`, missing before the first sample, an outlier when it is not finite or jumps away
// from the linear extrapolation of the two previous good samples by more than `outlier_m`
// (position streams). After a gap beyond the timeout, or three consecutive outliers, the
// track restarts from the new sample.
class SensorWatchdog {
 public:
  SensorWatchdog(double timeout_s, double outlier_m) noexcept
      : timeout_s_(timeout_s), outlier_m_(outlier_m) {}
  // A new measurement (3-D position) at time t; returns its status (an outlier is not kept as
  // the last good sample).
  SensorStatus measure(double t_s, const std::array<double, 3>& value) noexcept;
  // The stream's status at time t (stale if no good sample within the timeout).
  [[nodiscard]] SensorStatus status(double t_s) const noexcept;
  [[nodiscard]] long outliers() const noexcept { return outliers_; }
  [[nodiscard]] const std::array<double, 3>& last_good() const noexcept { return last_; }

 private:
  double timeout_s_, outlier_m_;
  int count_ = 0;
  double t_last_ = 0.0, t_prev_ = 0.0;
  std::array<double, 3> last_{}, prev_{};
  bool last_was_outlier_ = false;
  int consecutive_outliers_ = 0;
  long outliers_ = 0;
};

}  // namespace mla::connect
