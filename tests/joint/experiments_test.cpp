// The thesis' joint experiments on the plant, analysed with mla::ident: the open-loop Bode
// test gives the bandwidths of Table 3.3 and the valve step the delays of Table 3.2, within
// 10 %, for the six joints; the identified gain curve finds the file's dead zone and offset.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mla/joint/experiments.hpp"
#include "mla/kin/arm_file.hpp"

namespace {

using namespace mla;

struct Row {
  const char* arm;
  int joint;
  double bandwidth_hz;  // Table 3.3
  double delay_s;       // Table 3.2 (the DCMA: < 0.10 s)
};
constexpr Row kRows[] = {{"olaf", 0, 0.56, 0.18}, {"olaf", 1, 0.56, 0.15},
                         {"olaf", 2, 1.85, 0.15}, {"dcma", 0, 0.25, 0.10},
                         {"dcma", 1, 0.54, 0.10}, {"dcma", 2, 0.25, 0.10}};

TEST(JointExperiments, BodeAndStepMatchTables32And33) {
  for (const Row& r : kRows) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(r.arm);
    const joint::BodeResult b =
        joint::bode_test(*arm.hydraulics, r.joint, arm.source, joint::BodeOptions{});
    const joint::StepTestResult s = joint::step_test(*arm.hydraulics, r.joint, arm.source);
    SCOPED_TRACE(std::string(r.arm) + " " + joint::kJointNames[r.joint]);
    std::printf("%s %s: bandwidth %.4f Hz (Table 3.3: %.2f), delay %.4f s (Table 3.2: %s%.2f)\n",
                r.arm, joint::kJointNames[r.joint], b.bandwidth_hz, r.bandwidth_hz, s.delay_s,
                std::string(r.arm) == "dcma" ? "< " : "", r.delay_s);
    EXPECT_NEAR(b.bandwidth_hz, r.bandwidth_hz, 0.10 * r.bandwidth_hz);
    EXPECT_NEAR(b.low_frequency_gain_db, 0.0, 0.5);  // K^-1 compensates K
    if (std::string(r.arm) == "olaf") {
      EXPECT_NEAR(s.delay_s, r.delay_s, 0.10 * r.delay_s);
    } else {
      EXPECT_LT(s.delay_s, r.delay_s);
      EXPECT_GT(s.delay_s, 0.0);
    }
    for (const auto& p : b.points) {
      if (p.frequency_hz < 2.0) {
        EXPECT_GT(p.coherence, 0.9) << p.frequency_hz;
      }
    }
  }
}

TEST(JointExperiments, GainCurveIdentificationFindsTheDeadZone) {
  for (const char* name : {"olaf", "dcma"}) {
    const kin::ArmModel arm = kin::load_builtin_loading_arm(name);
    for (int j = 0; j < joint::kJoints; ++j) {
      const kin::HydraulicJointSpec& spec = arm.hydraulics->joints[static_cast<std::size_t>(j)];
      const ident::GainCurve c = joint::identify_gain_curve(*arm.hydraulics, j, arm.source);
      // The sweep's steps are 0.1 % near zero: the dead zone's edges within a step or two.
      EXPECT_NEAR(c.dead_zone_low, spec.dead_zone_low, 0.0025) << name << j;
      EXPECT_NEAR(c.dead_zone_high, spec.dead_zone_high, 0.0025) << name << j;
      EXPECT_NEAR(c.offset, 0.5 * (spec.dead_zone_low + spec.dead_zone_high), 0.0025);
      // K^-1 then K is close to the identity over the fitted range.
      for (double f : {-0.9, -0.5, -0.2, 0.2, 0.5, 0.9}) {
        const double w = f > 0 ? f * c.inverse.w_max : -f * c.inverse.w_min;
        const double back = spec.steady_velocity(c.inverse.command(w));
        EXPECT_NEAR(back, w, 0.06 * std::abs(w) + 0.002) << name << j << " " << f;
      }
    }
  }
}

TEST(JointExperiments, BadOptionsAreRefused) {
  const kin::ArmModel arm = kin::load_builtin_loading_arm("olaf");
  joint::BodeOptions o;
  o.f_max_hz = 20.0;
  EXPECT_THROW((void)joint::bode_test(*arm.hydraulics, 0, arm.source, o), std::invalid_argument);
  EXPECT_THROW((void)joint::bode_test(*arm.hydraulics, 3, arm.source, {}), std::invalid_argument);
  EXPECT_THROW((void)joint::step_test(*arm.hydraulics, 0, arm.source, 0.0), std::invalid_argument);
  EXPECT_THROW((void)joint::joint_index("gamma"), std::invalid_argument);
  // A delay shorter than the valve's own lag is refused, naming the key.
  kin::ArmHydraulics h = *arm.hydraulics;
  h.joints[2].delay_s = 0.01;
  h.joints[2].bandwidth_hz = 0.05;  // a 2 % lag of 0.064 s
  try {
    joint::Plant p(h, 1, "arm.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm.yaml: hydraulics.joints.beta.delay_s: 0.01"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
