// The hot-path functions allocate nothing: a counting global operator new watches them.
#include <gtest/gtest.h>

#include "../alloc_counter.hpp"
#include "mla/kin/arm_file.hpp"
#include "test_util.hpp"

namespace mla::kin {
namespace {

TEST(Allocation, HotPathAllocatesNothing) {
  const ArmModel arm = load_builtin_loading_arm("dcma");
  const SerialArmModel iiwa = load_builtin_serial_arm("iiwa");
  const FlngAttitude att{0.05, -0.03, 0.2};
  const JointReadings r{0.1, 0.4, 0.2, 0.0, 0.1};
  JacobianTransposeIkOptions opt;
  opt.max_iterations = 200;
  DhVector q = iiwa.home;
  double sink = 0;
  const mla::test::AllocationScope allocations;
  for (int n = 0; n < 100; ++n) {
    const Eigen::Isometry3d X = forward_kinematics(arm, r, att);
    const IkResult ik = inverse_kinematics(arm, X, att);
    sink += ik.physical().readings.alpha_rad;
    sink += readings_jacobian(arm, r, att)(0, 0) + dh_jacobian(arm, r, att)(1, 1);
    sink += dh_from_readings(r, att)[3] + readings_from_dh(dh_from_readings(r, att), att).beta_rad;
    const Eigen::Isometry3d Y = serial_forward_kinematics(iiwa, q);
    sink += dh_geometric_jacobian(iiwa.chain, q)(2, 3);
    const JacobianTransposeIkResult jr = jacobian_transpose_ik(iiwa, Y, iiwa.home, opt);
    sink += jr.position_residual_m;
    sink += target_in_front_of_manifold(X, 1.5).translation().y();
  }
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace mla::kin
