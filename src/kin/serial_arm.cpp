#include "mla/kin/serial_arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mla::kin {

void SerialArmModel::validate() const {
  if (name.empty()) throw std::invalid_argument("name: must not be empty");
  chain.validate();
  if (links) {
    double mass = 0.0;
    for (int i = 0; i < chain.joint_count; ++i) {
      (*links)[static_cast<std::size_t>(i)].validate("links[" + std::to_string(i) + "]");
      mass += (*links)[static_cast<std::size_t>(i)].mass_kg;
    }
    if (!(mass > 0.0)) throw std::invalid_argument("links: the bodies have no mass");
  }
  for (int i = 0; i < chain.joint_count; ++i) {
    const JointSpec& j = joints[static_cast<std::size_t>(i)];
    const std::string where = "joints[" + std::to_string(i) + "] (" + j.name + ")";
    if (j.name.empty())
      throw std::invalid_argument("joints[" + std::to_string(i) + "].name: empty");
    if (!std::isfinite(j.min_rad) || !std::isfinite(j.max_rad) || !(j.min_rad < j.max_rad)) {
      throw std::invalid_argument(where + ".range: must be finite with min < max");
    }
    if (!(j.velocity_max_rad_s > 0.0) || !(j.acceleration_max_rad_s2 > 0.0) ||
        !(j.jerk_max_rad_s3 > 0.0)) {
      throw std::invalid_argument(where + ": velocity, acceleration and jerk limits must be > 0");
    }
  }
  if (home.size() != chain.joint_count) {
    throw std::invalid_argument("home: must have " + std::to_string(chain.joint_count) +
                                " values, has " + std::to_string(home.size()));
  }
  int violated = -1;
  if (!within_limits(home, &violated)) {
    throw std::invalid_argument("home: joint " + joints[static_cast<std::size_t>(violated)].name +
                                " outside its range");
  }
}

bool SerialArmModel::within_limits(const DhVector& q, int* violated) const noexcept {
  for (int i = 0; i < chain.joint_count && i < q.size(); ++i) {
    const JointSpec& j = joints[static_cast<std::size_t>(i)];
    if (!(q[i] >= j.min_rad - 1e-12 && q[i] <= j.max_rad + 1e-12)) {
      if (violated != nullptr) *violated = i;
      return false;
    }
  }
  return true;
}

void SerialArmModel::clamp(DhVector& q) const noexcept {
  for (int i = 0; i < chain.joint_count && i < q.size(); ++i) {
    const JointSpec& j = joints[static_cast<std::size_t>(i)];
    q[i] = std::clamp(q[i], j.min_rad, j.max_rad);
  }
}

Eigen::Isometry3d serial_forward_kinematics(const SerialArmModel& model,
                                            const DhVector& q) noexcept {
  return dh_forward(model.chain, q);
}

void JacobianTransposeIkOptions::validate() const {
  auto fail = [](const std::string& field, double value, const char* constraint) {
    throw std::invalid_argument("JacobianTransposeIkOptions." + field + " = " +
                                std::to_string(value) + ": " + constraint);
  };
  if (max_iterations <= 0 || max_iterations > kMaxJacobianTransposeIterations)
    fail("max_iterations", max_iterations, "must be in [1, 1000000]");
  if (!(position_tolerance_m > 0.0) || !std::isfinite(position_tolerance_m))
    fail("position_tolerance_m", position_tolerance_m, "must be finite and > 0");
  if (!(orientation_tolerance_rad > 0.0) || !std::isfinite(orientation_tolerance_rad))
    fail("orientation_tolerance_rad", orientation_tolerance_rad, "must be finite and > 0");
  if (!(gain >= 0.0) || !std::isfinite(gain)) fail("gain", gain, "must be finite and >= 0");
  if (!(orientation_weight_m > 0.0) || !std::isfinite(orientation_weight_m))
    fail("orientation_weight_m", orientation_weight_m, "must be finite and > 0");
}

const char* to_string(JacobianTransposeIkStatus status) noexcept {
  switch (status) {
    case JacobianTransposeIkStatus::Converged:
      return "converged";
    case JacobianTransposeIkStatus::MaxIterations:
      return "max iterations reached";
    case JacobianTransposeIkStatus::Stalled:
      return "stalled (joint bound or local minimum)";
    case JacobianTransposeIkStatus::InvalidInput:
      return "invalid input";
  }
  return "unknown";
}

JacobianTransposeIkResult jacobian_transpose_ik(
    const SerialArmModel& model, const Eigen::Isometry3d& X_0f_target, const DhVector& q_initial,
    const JacobianTransposeIkOptions& options) noexcept {
  JacobianTransposeIkResult result;
  const int n = model.chain.joint_count;
  if (q_initial.size() != n || !q_initial.allFinite() || !X_0f_target.matrix().allFinite()) {
    result.status = JacobianTransposeIkStatus::InvalidInput;
    result.reason = "invalid input: non-finite target or initial configuration of the wrong size";
    result.q = q_initial;
    return result;
  }
  if (X_0f_target.translation().cwiseAbs().maxCoeff() > kMaxTargetDistanceM) {
    result.status = JacobianTransposeIkStatus::InvalidInput;
    result.reason = "invalid input: the target position is beyond 1e6 m";
    result.q = q_initial;
    return result;
  }
  DhVector q = q_initial;
  if (options.respect_joint_limits) model.clamp(q);
  const double w = options.orientation_weight_m;
  const int rows = options.position_only ? 3 : 6;
  using Error = Eigen::Matrix<double, 6, 1>;
  int stalled_steps = 0;
  for (int it = 0;; ++it) {
    const DhFrames frames = dh_frames(model.chain, q);
    const Eigen::Vector3d e_p = X_0f_target.translation() - frames.X_0tool.translation();
    const Eigen::Vector3d e_o = rotation_error(X_0f_target.linear(), frames.X_0tool.linear());
    result.position_residual_m = e_p.norm();
    result.orientation_residual_rad = e_o.norm();
    result.iterations = it;
    const bool converged = result.position_residual_m <= options.position_tolerance_m &&
                           (options.position_only ||
                            result.orientation_residual_rad <= options.orientation_tolerance_rad);
    if (converged) {
      result.success = true;
      result.status = JacobianTransposeIkStatus::Converged;
      result.reason = "converged";
      break;
    }
    if (it >= options.max_iterations) {
      result.status = JacobianTransposeIkStatus::MaxIterations;
      result.reason = "tolerance not reached within max_iterations";
      break;
    }
    Error e;
    e.head<3>() = e_p;
    e.tail<3>() = w * e_o;
    DhJacobian J = dh_geometric_jacobian(model.chain, frames);
    J.bottomRows<3>() *= w;
    DhVector g = J.topRows(rows).transpose() * e.head(rows);
    if (options.respect_joint_limits) {
      // A joint at its bound whose gradient pushes it further out takes no part in the step
      // (its column is dropped), so the adaptive gain is computed for the joints that move.
      for (int j = 0; j < n; ++j) {
        const JointSpec& s = model.joints[static_cast<std::size_t>(j)];
        if ((q[j] >= s.max_rad && g[j] > 0.0) || (q[j] <= s.min_rad && g[j] < 0.0)) {
          g[j] = 0.0;
          J.col(j).setZero();
        }
      }
    }
    double alpha = options.gain;
    if (alpha == 0.0) {
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> Jg = J.topRows(rows) * g;
      const double den = Jg.squaredNorm();
      alpha = den > 0.0 ? e.head(rows).dot(Jg) / den : 0.0;
    }
    DhVector q_next = q + alpha * g;
    if (options.respect_joint_limits) model.clamp(q_next);
    const double step = (q_next - q).cwiseAbs().maxCoeff();
    q = q_next;
    stalled_steps = step < 1e-15 ? stalled_steps + 1 : 0;
    if (stalled_steps >= 5) {
      result.status = JacobianTransposeIkStatus::Stalled;
      result.reason =
          "stalled: the step vanished before convergence (joint bound or local minimum)";
      result.iterations = it + 1;
      break;
    }
  }
  result.q = q;
  return result;
}

}  // namespace mla::kin
