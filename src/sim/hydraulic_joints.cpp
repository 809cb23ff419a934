#include "mla/sim/hydraulic_joints.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mla/joint/experiments.hpp"

namespace mla::sim {

namespace {

const kin::ArmHydraulics& hydraulics_of(const kin::ArmModel& arm) {
  if (!arm.hydraulics) {
    throw std::invalid_argument(arm.source +
                                ": no hydraulics section: the hydraulic joints need it "
                                "(docs/joint.md)");
  }
  return *arm.hydraulics;
}

joint::JointController controller_of(const kin::ArmModel& arm, int j, double te) {
  const kin::ArmHydraulics& h = hydraulics_of(arm);
  return joint::JointController(joint::gains_of(h.joints[static_cast<std::size_t>(j)]),
                                joint::identify_gain_curve(h, j, arm.source).inverse, te,
                                h.derivative_samples);
}

}  // namespace

HydraulicJoints::HydraulicJoints(const kin::ArmModel& arm, double controller_period_s,
                                 std::uint64_t seed)
    : te_(controller_period_s),
      plant_(hydraulics_of(arm), seed, arm.source),
      load_(arm),
      controllers_{controller_of(arm, 0, controller_period_s),
                   controller_of(arm, 1, controller_period_s),
                   controller_of(arm, 2, controller_period_s)} {
  const double n = controller_period_s / joint::kPlantStepS;
  if (!(n >= 1.0) || std::abs(n - std::round(n)) > 1e-9 * n) {
    throw std::invalid_argument("hydraulic joints: the controller period " +
                                std::to_string(controller_period_s) +
                                " s is not a whole number of plant steps (1 ms)");
  }
}

void HydraulicJoints::reset(const std::array<otg::State, kArmActuatedJoints>& state) noexcept {
  joint::JointArray q{};
  for (int j = 0; j < joint::kJoints; ++j) q[static_cast<std::size_t>(j)] = state[static_cast<std::size_t>(j)].p;
  plant_.reset(q);
  measured_ = plant_.read_encoders();
  for (int j = 0; j < joint::kJoints; ++j) {
    controllers_[static_cast<std::size_t>(j)].reset(measured_[static_cast<std::size_t>(j)]);
  }
  error_max_.fill(0.0);
}

std::array<otg::Sample, kArmActuatedJoints> HydraulicJoints::step(
    const std::array<otg::Sample, kArmActuatedJoints>& reference, double dt_s) noexcept {
  if (std::abs(dt_s - te_) > 1e-9 * te_) ++mismatches_;
  joint::JointArray u{}, q{}, qd{}, qdd{};
  for (std::size_t j = 0; j < joint::kJoints; ++j) {
    u[j] = controllers_[j].update({reference[j].p, reference[j].v, reference[j].a}, measured_[j]);
    const joint::JointState& s = plant_.state(static_cast<int>(j));
    q[j] = s.q_rad;
    qd[j] = s.v_rad_s;
    qdd[j] = s.a_rad_s2;
  }
  // The joints' own inertia is in the valve dynamics (Table 3.3 was measured on the arm): the
  // load is the rest of the dynamics, gravity and the velocity terms (qdd = 0).
  const dyn::BaseMotion still;
  (void)qdd;
  const joint::JointArray load = load_.torques(q, qd, {}, 0.0, reference[3].p, still);
  if (!plant_.step(u, load, dt_s)) ++mismatches_;
  measured_ = plant_.read_encoders();
  std::array<otg::Sample, kArmActuatedJoints> out = reference;  // gamma: ideal
  for (std::size_t j = 0; j < joint::kJoints; ++j) {
    const joint::JointState& s = plant_.state(static_cast<int>(j));
    error_max_[j] = std::max(error_max_[j], std::abs(s.q_rad - reference[j].p));
    out[j] = {measured_[j], controllers_[j].terms().measured_velocity, s.a_rad_s2, 0.0};
  }
  return out;
}

double HydraulicJoints::tracking_error_max_rad() const noexcept {
  return *std::max_element(error_max_.begin(), error_max_.end());
}

}  // namespace mla::sim
