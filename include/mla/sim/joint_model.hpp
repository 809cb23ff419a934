// The joints between the trajectory generator and the arm (thesis Fig. 5.21: joint controller
// and plant). The simulations drive their joints through this interface:
//  - hydraulic (the default): the thesis' joint controllers (Sec. 5.3.1) on the hydraulic
//    plant of mla::joint (Sec. 3.2), sim::HydraulicJoints;
//  - ideal: q = q_ref, the thesis' assumption of Sec. 5.1 (valid when the references respect
//    the limits of Table 5.5).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "mla/kin/loading_arm.hpp"
#include "mla/otg/types.hpp"

namespace mla::sim {

inline constexpr int kArmActuatedJoints = kin::kActuatedJointCount;  // phi, alpha, beta, gamma
inline constexpr int kValveJoints = 3;  // phi, alpha, beta: the hydraulic joints

// One cycle's commands to the joints, as a controller sends them to the arm's PLC: the drive's
// references (the set-points of the swivel gamma, which has no hydraulics, and of ideal
// joints) [rad, rad/s, ...] and the spool commands of the hydraulic joints phi, alpha, beta
// (mla::joint::Plant's normalised valve input; 0 centred).
struct JointCommand {
  std::array<otg::Sample, kArmActuatedJoints> reference{};
  std::array<double, kValveJoints> valve{};
};

// The controller's half of the joints: turns the drive's references and the encoders into the
// joints' commands (the hydraulic joints' controllers of Sec. 5.3.1; ideal joints pass the
// references on). Allocation-free and noexcept.
class JointControllers {
 public:
  virtual ~JointControllers() = default;
  // Restarts from rest at the encoders' angles [rad] (bumpless).
  virtual void reset(const std::array<double, kArmActuatedJoints>& encoders_rad) noexcept = 0;
  // One controller period: the references and this cycle's encoders [rad] -> the command.
  [[nodiscard]] virtual JointCommand command(
      const std::array<otg::Sample, kArmActuatedJoints>& reference,
      const std::array<double, kArmActuatedJoints>& encoders_rad) noexcept = 0;
  // Each joint's speed as the controller measured it in the last command() [rad/s] (the
  // controllers' fit of the encoders; the reference's for a joint without a controller).
  [[nodiscard]] virtual std::array<double, kArmActuatedJoints> measured_velocity_rad_s()
      const noexcept = 0;
  // How long the joints take to answer a change of their references [s] (the longest joint's
  // transport delay plus its valve time constant; 0 for ideal joints): a stop begins that late.
  [[nodiscard]] virtual double response_lag_s() const noexcept { return 0.0; }
};

// The arm's half: the joints that the commands move, with their encoders. Allocation-free and
// noexcept.
class JointPlant {
 public:
  virtual ~JointPlant() = default;
  // Places every joint at rest at `angles_rad` [rad].
  virtual void reset(const std::array<double, kArmActuatedJoints>& angles_rad) noexcept = 0;
  // After a step() under the drive's command, the joints held at `angles_rad` [rad] by the
  // clamped coupler (the arm goes where the manifold takes it), their drive's state kept
  // (JointPlant with dynamics: velocity, valve, delay line), the encoders reading there.
  virtual void hold_at(const std::array<double, kArmActuatedJoints>& angles_rad) noexcept {
    reset(angles_rad);
  }
  // The joints under `command` for dt_s [s].
  virtual void step(const JointCommand& command, double dt_s) noexcept = 0;
  // The encoders' reading after the last step() or reset() (noise and quantization) [rad].
  [[nodiscard]] virtual const std::array<double, kArmActuatedJoints>& encoders_rad()
      const noexcept = 0;
  // The joints' true angles [rad] and, for a joint with a plant, its acceleration [rad/s^2].
  [[nodiscard]] virtual std::array<double, kArmActuatedJoints> angles_rad() const noexcept = 0;
  [[nodiscard]] virtual double acceleration_rad_s2(int /*joint*/) const noexcept { return 0.0; }
  // An injected fault: joint j's (phi 0, alpha 1, beta 2) valve stuck closed while `stuck`.
  virtual void set_valve_stuck(int /*joint*/, bool /*stuck*/) noexcept {}
};

class JointModel {
 public:
  virtual ~JointModel() = default;
  // Places every joint at rest at the positions of `state` [rad].
  virtual void reset(const std::array<otg::State, kArmActuatedJoints>& state) = 0;
  // One controller period `dt_s` [s]: the joints receive their references (position,
  // velocity, acceleration, jerk) and return their measured state (encoders) [rad, rad/s, ...].
  [[nodiscard]] virtual std::array<otg::Sample, kArmActuatedJoints> step(
      const std::array<otg::Sample, kArmActuatedJoints>& reference, double dt_s) = 0;
  // The joints' true angles after the last step() (or reset()) [rad]: the arm's pose, which
  // the encoders read with their noise and quantization.
  [[nodiscard]] virtual std::array<double, kArmActuatedJoints> angles_rad() const = 0;
  // An injected fault: joint j's (phi 0, alpha 1, beta 2) valve stuck closed while `stuck`.
  // Joints without valves (ideal) cannot have it: the scenarios refuse it for them.
  virtual void set_valve_stuck(int /*joint*/, bool /*stuck*/) noexcept {}
  // How long the joints take to answer a change of their references [s] (the longest joint's
  // transport delay plus its valve time constant; 0 for ideal joints): a stop begins that late.
  [[nodiscard]] virtual double response_lag_s() const noexcept { return 0.0; }
};

// q = q_ref: the joints follow their references exactly.
class IdealJoints final : public JointModel {
 public:
  void reset(const std::array<otg::State, kArmActuatedJoints>& state) noexcept override {
    for (int j = 0; j < kArmActuatedJoints; ++j) angles_[j] = state[j].p;
  }
  [[nodiscard]] std::array<otg::Sample, kArmActuatedJoints> step(
      const std::array<otg::Sample, kArmActuatedJoints>& reference, double) noexcept override {
    for (int j = 0; j < kArmActuatedJoints; ++j) angles_[j] = reference[j].p;
    return reference;
  }
  [[nodiscard]] std::array<double, kArmActuatedJoints> angles_rad() const noexcept override {
    return angles_;
  }

 private:
  std::array<double, kArmActuatedJoints> angles_{};
};

enum class JointKind { Hydraulic, Ideal };
[[nodiscard]] const char* to_string(JointKind kind) noexcept;
// "hydraulic" or "ideal"; std::invalid_argument listing them otherwise.
[[nodiscard]] JointKind joint_kind_from_string(const std::string& text);

// The joints of a simulation of `arm` at the controller period `controller_period_s` [s],
// the encoders' noise seeded by `seed`. Hydraulic needs the arm's `hydraulics:` and inertial
// data and a period that is a whole number of the plant's 1 ms steps (std::invalid_argument
// naming the arm file or the period otherwise).
// make_joint_model's checks, without building anything: std::invalid_argument prefixed with
// `where` and "joints = hydraulic: ".
void check_joint_model(JointKind kind, const kin::ArmModel& arm, double controller_period_s,
                       const std::string& where);
// The two halves of the same joints, for a controller and a plant in separate processes (or
// loops): their composition is make_joint_model's model. The plant's encoder noise is seeded
// by `seed`.
[[nodiscard]] std::unique_ptr<JointControllers> make_joint_controllers(JointKind kind,
                                                                       const kin::ArmModel& arm,
                                                                       double controller_period_s);
[[nodiscard]] std::unique_ptr<JointPlant> make_joint_plant(JointKind kind, const kin::ArmModel& arm,
                                                           std::uint64_t seed);
[[nodiscard]] std::unique_ptr<JointModel> make_joint_model(JointKind kind,
                                                           const kin::ArmModel& arm,
                                                           double controller_period_s,
                                                           std::uint64_t seed);

}  // namespace mla::sim
