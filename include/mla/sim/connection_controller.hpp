// The controller of the automatic connection (thesis Fig. 5.21, Sec. 5.3), one PLC cycle at a
// time, on what a controller next to the arm's PLC has: the total station's and the IMU's raw
// samples (watched here: stale, missing, outliers), the encoders, and the operator's command.
// It runs the connection procedure (mla::connect), the prediction, IK, the joint drive
// (planning and trajectory generator) with the safe deployment path, the clearance monitor and
// the joint controllers, and returns the joints' command and its status. The simulation
// (connection.hpp) runs it against the simulated plant in one loop; `mla control` runs it
// against a real or simulated PLC. Deterministic for its inputs.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mla/connect/procedure.hpp"
#include "mla/sim/clearance.hpp"
#include "mla/sim/connection.hpp"
#include "mla/sim/joint_drive.hpp"
#include "mla/sim/joint_model.hpp"
#include "mla/sim/pose_prediction.hpp"
#include "mla/sim/sensors.hpp"

namespace mla::sim {

// One cycle's measurements, as they reach the controller.
struct ControllerInput {
  double t_s = 0.0;  // the controller's clock [s]
  // A new total-station sample of the manifold pose in R_0 (x, y, z [m], roll, pitch, yaw
  // [rad]) this cycle, unwatched (an outlier is the watchdog's to reject).
  std::optional<PoseVector> total_station;
  // A new IMU sample of the FLNG attitude (roll, pitch, yaw [rad]) this cycle.
  std::optional<std::array<double, 3>> imu;
  // The encoders after the joints' last period [rad] (phi, alpha, beta, gamma).
  std::array<double, kArmActuatedJoints> encoders_rad{};
  connect::Command command = connect::Command::None;  // the operator's button, if any
  // Who gave the command, for the event log (a static string, e.g. "operator's screen";
  // nullptr: the control deck, unnamed).
  const char* command_source = nullptr;
  // The link to the joints is lost (no fresh encoders): the procedure stops the arm.
  bool encoders_lost = false;
  // A fault of the controller's own process (e.g. deadline misses), in words (a static
  // string; nullptr: none): a drive fault, the procedure stops the arm, logged once per rise.
  const char* process_fault = nullptr;
};

// What the controller reports with each cycle's command (the PLC's status words; the
// simulation's recorder).
struct ControllerStatus {
  connect::CycleOutput procedure;  // phase, alarms, mode flags
  double target_distance_m = 0.0;  // d_p now
  std::array<double, kArmActuatedJoints> q_target_rad{};  // IK of the estimated target
  // The coupler is in the no-go volume it entered to connect, on its way out (clearance.hpp).
  bool leaving_no_go = false;
  bool deployed = false;  // a deploy command has been accepted since the start
  // The sensor streams' health as the watchdogs judged it this cycle (indexed by
  // connect::Sensor), whether or not the phase turns it into an alarm; false in `known` where
  // the status came through a link that does not carry it (the PLC's registers).
  std::array<connect::SensorStatus, connect::kSensorCount> sensors{};
  bool sensors_known = true;
  // The clearance monitor's view (connect::CycleInput): the phase's clearance on the estimates
  // [m] (+inf: not monitored), how much of it a stop begun now would use up, and how much the
  // present closing would use up over the stop's time [m].
  double clearance_estimate_m = std::numeric_limits<double>::infinity();
  double clearance_stop_distance_m = 0.0;
  double clearance_closing_m = 0.0;
};

struct ControllerCycle {
  JointCommand joints;  // in freewheel: the last references (the valves are centred)
  ControllerStatus status;
};

// What the controller counts and logs over a run (the metrics it can know: no true pose).
struct ControllerLog {
  ConnectionMetrics metrics;  // the counters, alarms and per-phase alarms, stops, fallbacks
  std::vector<ConnectionEvent> events;
};

class ConnectionController {
 public:
  // `scenario`: validated, and kept by reference. `oracle`: the true manifold motion, for
  // HorizonReference::Oracle only (a simulation's perfect future; null elsewhere, where an
  // oracle scenario is refused). `manifold_at_start`: the manifold's estimate until the first
  // good total-station sample (its nominal pose in R_0). Throws std::invalid_argument naming
  // the scenario for a parking pose the generator refuses, or an oracle reference without an
  // oracle.
  ConnectionController(const ConnectionScenario& scenario, const ManifoldMotion* oracle,
                       const PoseVector& manifold_at_start);
  ~ConnectionController();
  ConnectionController(const ConnectionController&) = delete;
  ConnectionController& operator=(const ConnectionController&) = delete;

  // A controller that comes up beside a running arm: the drive and the joint controllers hold
  // the encoders' angles [rad] (no motion without a new operator command).
  void start_from(const std::array<double, kArmActuatedJoints>& encoders_rad);
  // One controller period. Allocation-free in steady state except for the event log.
  [[nodiscard]] ControllerCycle cycle(const ControllerInput& input);

  [[nodiscard]] const ControllerLog& log() const noexcept;
  // The log, finished (the end-of-run counters), moved out.
  [[nodiscard]] ControllerLog finish();
  [[nodiscard]] connect::Phase phase() const noexcept;
  // When the current phase began [s] (the controller's clock).
  [[nodiscard]] double phase_since_s() const noexcept;
  // The coupler in R_0 from the encoders and the estimated attitude [m] (last cycle).
  [[nodiscard]] const Eigen::Vector3d& coupler_estimate() const noexcept;
  // The estimated manifold pose in R_0 (the last good total-station sample).
  [[nodiscard]] const PoseVector& manifold_estimate() const noexcept;
  // The estimated FLNG attitude (roll, pitch, yaw [rad]; the last good IMU sample).
  [[nodiscard]] const std::array<double, 3>& attitude_estimate() const noexcept;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mla::sim
