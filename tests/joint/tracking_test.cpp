// The hydraulic joints in closed loop (sim::HydraulicJoints: plant + the controllers of Sec.
// 5.3.1) on jerk-limited rest-to-rest moves at the limits of Table 5.5, every joint moving at
// once: the tracking error q - q_ref of every joint. The thesis keeps it below 0.2 deg on the
// real arms; this model with Table 5.4's gains reaches 0.2-0.7 deg (docs/results.md): the
// bound checked here is the model's, 1 deg, so that a regression shows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "alloc_counter.hpp"
#include "mla/kin/arm_file.hpp"
#include "mla/sim/hydraulic_joints.hpp"
#include "mla/sim/joint_drive.hpp"

namespace {

using namespace mla;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Tracking {
  std::array<double, 3> error_max_deg{};
  long allocations = 0;
};

// From the parking pose to `move_deg` away and back, twice, at the limits of the arm file.
Tracking track(const char* name, const std::array<double, 3>& move_deg, std::uint64_t seed) {
  const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
  const double te = arm.hydraulics->controller_period_s;
  plan::PlannerOptions po = sim::simulation_planner_options(10);
  po.planning_period_s = 10 * te;
  sim::JointDrive drive(arm, te, sim::PlannerKind::Reactive, po);
  sim::HydraulicJoints joints(arm, te, seed);
  const sim::JointValues park{arm.parking.phi_rad, arm.parking.alpha_rad - 20 * kDeg,
                              arm.parking.beta_rad - 20 * kDeg, 0.0};
  std::array<otg::State, 4> start{};
  for (int j = 0; j < 4; ++j) start[j] = {park[j], 0.0, 0.0};
  EXPECT_TRUE(drive.reset(start).ok());
  joints.reset(start);
  sim::JointValues away = park;
  for (int j = 0; j < 3; ++j) away[j] += move_deg[j] * kDeg;
  Tracking out;
  mla::test::AllocationScope scope;
  for (int leg = 0; leg < 4; ++leg) {
    drive.set_setpoints(leg % 2 == 0 ? away : park);
    for (int k = 0; k < static_cast<int>(std::lround(40.0 / te)); ++k) {
      const sim::JointDrive::Cycle c = drive.step();
      (void)joints.step(c.reference, te);
    }
  }
  out.allocations = scope.count();
  for (int j = 0; j < 3; ++j) out.error_max_deg[j] = joints.tracking_error_max_rad(j) / kDeg;
  EXPECT_EQ(drive.limit_violations(), 0);
  EXPECT_EQ(joints.period_mismatches(), 0);
  EXPECT_EQ(joints.plant().stall_steps(), 0);
  return out;
}

TEST(HydraulicTracking, JointErrorsAtTheLimitsOfTable55) {
  for (const char* name : {"olaf", "dcma"}) {
    const Tracking t = track(name, {15.0, 10.0, 15.0}, 1);
    std::printf("%s: max |q - q_ref| phi %.3f deg, alpha %.3f deg, beta %.3f deg\n", name,
                t.error_max_deg[0], t.error_max_deg[1], t.error_max_deg[2]);
    for (int j = 0; j < 3; ++j) EXPECT_LE(t.error_max_deg[j], 1.0) << name << " " << j;
    EXPECT_EQ(t.allocations, 0);
  }
}

}  // namespace
