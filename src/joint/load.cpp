#include "mla/joint/load.hpp"

#include "mla/dyn/arms.hpp"

namespace mla::joint {

ArmLoad::ArmLoad(const kin::ArmModel& arm) : model_(dyn::loading_arm_multibody(arm)) {}

JointArray ArmLoad::torques(const JointArray& q, const JointArray& qd, const JointArray& qdd,
                            double theta_deck_rad, double gamma_rad,
                            const dyn::BaseMotion& base) const noexcept {
  const int n = model_.coordinate_count;
  dyn::Coordinates c = dyn::Coordinates::Zero(n), cd = dyn::Coordinates::Zero(n),
                   cdd = dyn::Coordinates::Zero(n);
  const int index[kJoints] = {dyn::kPhi, dyn::kAlpha, dyn::kBeta};
  for (int j = 0; j < kJoints; ++j) {
    c[index[j]] = q[static_cast<std::size_t>(j)];
    cd[index[j]] = qd[static_cast<std::size_t>(j)];
    cdd[index[j]] = qdd[static_cast<std::size_t>(j)];
  }
  c[dyn::kThetaDeck] = theta_deck_rad;
  c[dyn::kGamma] = gamma_rad;
  const dyn::Coordinates tau = dyn::rnea(model_, c, cd, cdd, base);
  return {tau[dyn::kPhi], tau[dyn::kAlpha], tau[dyn::kBeta]};
}

}  // namespace mla::joint
