#include "mla/kin/inertia.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "mla/core/yaml_reader.hpp"  // format_number

namespace mla::kin {

namespace {

// Beyond these a value is a typo (a 1e9 kg link), and the dynamics would lose every digit.
constexpr double kMaxMassKg = 1e7;
constexpr double kMaxComM = 1000.0;

std::string num(double v) { return core::format_number(v); }

}  // namespace

Eigen::Matrix3d BodyInertia::tensor(double ixx, double iyy, double izz, double ixy, double ixz,
                                    double iyz) noexcept {
  Eigen::Matrix3d I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return I;
}

void BodyInertia::validate(const std::string& what) const {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0 || mass_kg > kMaxMassKg) {
    throw std::invalid_argument(what + ": mass_kg = " + num(mass_kg) + ": expected 0 to " +
                                num(kMaxMassKg) + " kg");
  }
  if (!com_m.allFinite() || com_m.cwiseAbs().maxCoeff() > kMaxComM) {
    throw std::invalid_argument(what + ": com_m must be finite, within " + num(kMaxComM) + " m");
  }
  const std::string problem = inertia_problem();
  if (!problem.empty()) throw std::invalid_argument(what + ": inertia_kgm2 " + problem);
}

std::string BodyInertia::inertia_problem() const {
  const Eigen::Matrix3d& I = inertia_com_kgm2;
  if (!I.allFinite()) return "must be finite";
  if (!(I - I.transpose()).isZero(1e-12 * I.cwiseAbs().maxCoeff())) return "must be symmetric";
  if (I.isZero(0.0)) return "";  // a point mass
  if (mass_kg == 0.0) return "must be 0 for a body without mass";
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(
                                I, Eigen::EigenvaluesOnly).eigenvalues();  // ascending
  const std::string moments = " (principal moments " + num(m[0]) + ", " + num(m[1]) + ", " +
                              num(m[2]) + " kg m^2)";
  if (!(m[0] > 1e-12 * m[2])) return "is not positive definite" + moments;
  if (m[0] + m[1] < m[2] * (1.0 - 1e-9)) {
    return "breaks the triangle inequality I1 + I2 >= I3" + moments + ": no rigid body has it";
  }
  return "";
}

void LoadingArmInertia::validate() const {
  static const char* kLinks[5] = {"links[0]", "links[1]", "links[2]", "links[3]", "links[4]"};
  for (int i = 0; i < 5; ++i) links[static_cast<std::size_t>(i)].validate(kLinks[i]);
  inboard_counterweight.validate("counterweights.inboard");
  outboard_counterweight.validate("counterweights.outboard");
  crank.validate("parallelogram.crank");
  rod.validate("parallelogram.rod");
  if (!std::isfinite(crank_length_m) || crank_length_m <= 0.0 || crank_length_m > kMaxComM) {
    throw std::invalid_argument("parallelogram.crank_length_m = " + num(crank_length_m) +
                                ": expected > 0 m");
  }
  // The free Style 80 must have an inertia to swing with (its forward dynamics divides by it).
  if (!(links[3].mass_kg + links[4].mass_kg > 0.0)) {
    throw std::invalid_argument("links[3], links[4]: the Style 80 and the coupler have no mass: "
                                "the free pendulum needs one");
  }
  if (!std::isfinite(style80_damping_nms_rad) || style80_damping_nms_rad < 0.0) {
    throw std::invalid_argument("style80_damping_nms_rad = " + num(style80_damping_nms_rad) +
                                ": expected >= 0");
  }
}

}  // namespace mla::kin
