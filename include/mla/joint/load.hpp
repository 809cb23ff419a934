// The load torques of the hydraulic joints phi, alpha, beta from the arm's rigid-body dynamics
// (mla::dyn, recursive Newton-Euler on the moving deck): what the cylinders must provide for
// the joints' motion, gravity and the deck's motion. The Style 80 is held at its deck angle
// theta_deck (its own torque is not the cylinders'); the swivel gamma at its given state.
// torques() is allocation-free and noexcept.
#pragma once

#include "mla/dyn/multibody.hpp"
#include "mla/joint/plant.hpp"
#include "mla/kin/loading_arm.hpp"

namespace mla::joint {

class ArmLoad {
 public:
  // Throws std::invalid_argument naming the arm file when it holds no inertial data.
  explicit ArmLoad(const kin::ArmModel& arm);

  // tau of phi, alpha, beta [N m] (generalized forces of the readings, docs/dyn.md) for their
  // angles [rad], rates [rad/s] and accelerations [rad/s^2], with theta_deck and gamma [rad].
  [[nodiscard]] JointArray torques(const JointArray& q, const JointArray& qd,
                                   const JointArray& qdd, double theta_deck_rad,
                                   double gamma_rad, const dyn::BaseMotion& base) const noexcept;

  [[nodiscard]] const dyn::Multibody& model() const noexcept { return model_; }

 private:
  dyn::Multibody model_;
};

}  // namespace mla::joint
