// The hydraulic joints in the loop (thesis Fig. 5.21: joint controller + plant): phi, alpha and
// beta are mla::joint's plant driven by the controllers of Sec. 5.3.1 (the arm file's gains:
// the thesis' tuning procedure run on the model, docs/joint.md; K^-1 identified on the plant
// by the thesis' sweep when built); their loads
// come from the arm's dynamics (mla::dyn) on a level, still deck, without the joints' own
// accelerations (their inertia is in the valve dynamics, whose bandwidth Table 3.3 measured on
// the arm): gravity and the velocity terms. The swivel gamma has no
// hydraulic data in the thesis (Sec. 3.2 leaves joint 5 aside) and follows its reference.
// step() returns what the sensors give: the encoder angles, the velocity of the controllers'
// parabola fit, and the plant's acceleration; it also records the tracking error q - q_ref of
// the true angles. reset() and step() are allocation-free and noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "mla/joint/controller.hpp"
#include "mla/joint/load.hpp"
#include "mla/joint/plant.hpp"
#include "mla/sim/joint_model.hpp"

namespace mla::sim {

// The controller's half: the joint controllers of Sec. 5.3.1 for phi, alpha, beta (the arm
// file's gains, K^-1 identified on the plant when built); gamma's reference passes on.
class HydraulicJointControllers final : public JointControllers {
 public:
  // Throws std::invalid_argument naming the arm file without `hydraulics:`.
  HydraulicJointControllers(const kin::ArmModel& arm, double controller_period_s);
  void reset(const std::array<double, kArmActuatedJoints>& encoders_rad) noexcept override;
  [[nodiscard]] JointCommand command(const std::array<otg::Sample, kArmActuatedJoints>& reference,
                                     const std::array<double, kArmActuatedJoints>& encoders_rad)
      noexcept override;
  [[nodiscard]] std::array<double, kArmActuatedJoints> measured_velocity_rad_s()
      const noexcept override {
    return velocity_;
  }
  [[nodiscard]] double response_lag_s() const noexcept override { return response_lag_s_; }
  [[nodiscard]] const joint::JointController& controller(int j) const noexcept {
    return controllers_[static_cast<std::size_t>(j)];
  }

 private:
  std::array<joint::JointController, joint::kJoints> controllers_;
  std::array<double, kArmActuatedJoints> velocity_{};
  double response_lag_s_ = 0.0;
};

// The arm's half: mla::joint's plant of phi, alpha, beta under the valve commands, loaded by
// the arm's dynamics on a level, still deck (gravity and the velocity terms; the joints' own
// inertia is in the valve dynamics); gamma follows its reference.
class HydraulicJointPlant final : public JointPlant {
 public:
  // Throws std::invalid_argument naming the arm file without `hydraulics:` or inertial data.
  HydraulicJointPlant(const kin::ArmModel& arm, std::uint64_t seed);
  void reset(const std::array<double, kArmActuatedJoints>& angles_rad) noexcept override;
  void step(const JointCommand& command, double dt_s) noexcept override;
  void hold_at(const std::array<double, kArmActuatedJoints>& angles_rad) noexcept override;
  [[nodiscard]] const std::array<double, kArmActuatedJoints>& encoders_rad()
      const noexcept override {
    return encoders_;
  }
  // phi, alpha, beta: the plant's angles; gamma: its last reference [rad].
  [[nodiscard]] std::array<double, kArmActuatedJoints> angles_rad() const noexcept override;
  [[nodiscard]] double acceleration_rad_s2(int j) const noexcept override {
    return j < joint::kJoints ? plant_.state(j).a_rad_s2 : 0.0;
  }
  // The valve command of joint j is held at zero (the spool centred) while `stuck`.
  void set_valve_stuck(int joint, bool stuck) noexcept override {
    if (joint >= 0 && joint < joint::kJoints) stuck_[static_cast<std::size_t>(joint)] = stuck;
  }
  // Steps the plant refused (a dt_s that is not a whole number of its 1 ms steps).
  [[nodiscard]] long refused_steps() const noexcept { return refused_; }
  [[nodiscard]] const joint::Plant& plant() const noexcept { return plant_; }

 private:
  joint::Plant plant_;
  joint::ArmLoad load_;
  std::array<double, kArmActuatedJoints> encoders_{};
  double gamma_rad_ = 0.0;
  std::array<bool, joint::kJoints> stuck_{};
  long refused_ = 0;
};

// Both halves in one loop (the simulations' joints): step() returns what the sensors give: the
// encoder angles, the velocity of the controllers' parabola fit, and the plant's acceleration;
// it also records the tracking error q - q_ref of the true angles.
class HydraulicJoints final : public JointModel {
 public:
  // The arm must carry `hydraulics:` and inertial data; controller_period_s is T_e, a whole
  // number of plant steps. Throws std::invalid_argument naming the arm file otherwise.
  HydraulicJoints(const kin::ArmModel& arm, double controller_period_s, std::uint64_t seed);
  // The constructor's checks of the arm and the period, without building anything.
  static void check(const kin::ArmModel& arm, double controller_period_s);

  void reset(const std::array<otg::State, kArmActuatedJoints>& state) noexcept override;
  [[nodiscard]] std::array<otg::Sample, kArmActuatedJoints> step(
      const std::array<otg::Sample, kArmActuatedJoints>& reference,
      double dt_s) noexcept override;
  // phi, alpha, beta: the plant's angles; gamma: its last reference [rad].
  [[nodiscard]] std::array<double, kArmActuatedJoints> angles_rad() const noexcept override {
    return plant_.angles_rad();
  }
  [[nodiscard]] double response_lag_s() const noexcept override {
    return controllers_.response_lag_s();
  }
  void set_valve_stuck(int joint, bool stuck) noexcept override {
    plant_.set_valve_stuck(joint, stuck);
  }

  // max |q - q_ref| of joint j (phi, alpha, beta) since reset() [rad], true angles.
  [[nodiscard]] double tracking_error_max_rad(int j) const noexcept {
    return error_max_[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] double tracking_error_max_rad() const noexcept;
  // Periods whose dt_s was not the controller period (the plant then steps dt_s anyway).
  [[nodiscard]] long period_mismatches() const noexcept { return mismatches_ + plant_.refused_steps(); }
  [[nodiscard]] const joint::Plant& plant() const noexcept { return plant_.plant(); }
  [[nodiscard]] const joint::JointController& controller(int j) const noexcept {
    return controllers_.controller(j);
  }

 private:
  double te_;
  HydraulicJointControllers controllers_;
  HydraulicJointPlant plant_;
  std::array<double, joint::kJoints> error_max_{};
  long mismatches_ = 0;
};

}  // namespace mla::sim
