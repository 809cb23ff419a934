// The hydraulic plant against closed forms: the steady-state gain, the delayed first- and
// second-order step responses, the load's pressure and the stall, the pump's saturation, the
// structural mode's free oscillation, the encoders, and the real-time contract.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "alloc_counter.hpp"
#include "mla/joint/load.hpp"
#include "mla/joint/plant.hpp"
#include "mla/kin/arm_file.hpp"

namespace {

using namespace mla;
using joint::JointArray;
using joint::kPlantStepS;

kin::ArmHydraulics hydraulics_of(const char* arm) {
  return *kin::load_builtin_loading_arm(arm).hydraulics;
}

kin::ArmHydraulics noise_free(kin::ArmHydraulics h) {
  for (auto& j : h.joints) j.encoder_noise_rad = j.encoder_resolution_rad = 0.0;
  return h;
}

TEST(Plant, FirstOrderStepIsTheDelayedExponential) {
  const kin::ArmHydraulics h = noise_free(hydraulics_of("dcma"));
  joint::Plant plant(h, 1, "dcma");
  const joint::JointPlantParameters& p = plant.parameters(0);
  ASSERT_EQ(p.spec.valve_order, 1);
  const double K = p.spec.steady_velocity(0.15);
  const double T = static_cast<double>(p.delay_steps) * kPlantStepS;
  double max_err = 0.0;
  for (int i = 1; i <= 5000; ++i) {
    ASSERT_TRUE(plant.step({0.15, 0.0, 0.0}, {}, kPlantStepS));
    const double t = i * kPlantStepS;
    const double v = t <= T ? 0.0 : K * (1.0 - std::exp(-(t - T) / p.tau_s));
    max_err = std::max(max_err, std::abs(plant.state(0).v_rad_s - v));
  }
  EXPECT_LT(max_err, 1e-9 * K);
  // The transport delay plus the dynamics' 2 % lag is the file's delay.
  EXPECT_NEAR(T + joint::dynamics_lag_s(p.spec), p.spec.delay_s, 0.5 * kPlantStepS);
}

TEST(Plant, SecondOrderStepIsTheDelayedUnderdampedResponse) {
  kin::ArmHydraulics h = noise_free(hydraulics_of("olaf"));
  h.joints[1].valve_order = 2;  // the shipped arms' valves are first order
  h.joints[1].damping_ratio = 0.5;
  joint::Plant plant(h, 1, "olaf");
  const joint::JointPlantParameters& p = plant.parameters(1);
  const double K = p.spec.steady_velocity(-0.1);
  const double T = static_cast<double>(p.delay_steps) * kPlantStepS;
  const double z = p.spec.damping_ratio, wn = p.omega_n_rad_s, wd = wn * std::sqrt(1 - z * z);
  double max_err = 0.0, q = 0.0;
  for (int i = 1; i <= 8000; ++i) {
    ASSERT_TRUE(plant.step({0.0, -0.1, 0.0}, {}, kPlantStepS));
    const double t = i * kPlantStepS - T;
    const double v = t <= 0.0 ? 0.0
                              : K * (1.0 - std::exp(-z * wn * t) *
                                               (std::cos(wd * t) + z / std::sqrt(1 - z * z) *
                                                                       std::sin(wd * t)));
    max_err = std::max(max_err, std::abs(plant.state(1).v_rad_s - v));
    q += 0.0;
  }
  EXPECT_LT(max_err, 1e-8 * std::abs(K));
  // The -3 dB bandwidth of wn^2 / (s^2 + 2 z wn s + wn^2) is the file's.
  const double w = 2 * std::numbers::pi * p.spec.bandwidth_hz;
  const double gain2 = 1.0 / (std::pow(1 - w * w / (wn * wn), 2) + std::pow(2 * z * w / wn, 2));
  EXPECT_NEAR(gain2, 0.5, 1e-12);
}

TEST(Plant, AngleIsTheIntegralOfTheVelocity) {
  joint::Plant plant(noise_free(hydraulics_of("olaf")), 1, "olaf");
  plant.reset({0.1, -0.2, 0.3});
  double integral = 0.0, v_prev = 0.0;
  for (int i = 0; i < 3000; ++i) {
    ASSERT_TRUE(plant.step({0.08, 0.0, 0.0}, {}, kPlantStepS));
    integral += 0.5 * (v_prev + plant.state(0).v_rad_s) * kPlantStepS;  // trapezoid
    v_prev = plant.state(0).v_rad_s;
  }
  EXPECT_NEAR(plant.state(0).q_rad - 0.1, integral, 1e-6);
  EXPECT_EQ(plant.state(1).q_rad, -0.2);  // closed valves: in the dead zone
  EXPECT_EQ(plant.state(2).q_rad, 0.3);
}

TEST(Plant, OpposingLoadSlowsByTheOrificeLawAndStallsBeyondTheSupply) {
  const kin::ArmHydraulics h = noise_free(hydraulics_of("dcma"));
  joint::Plant plant(h, 1, "dcma");
  const joint::JointPlantParameters& p = plant.parameters(2);
  const double ps = h.supply_pressure_pa;
  const double capacity_push = ps * p.displacement_push_m3_rad;  // [N m]
  for (double fraction : {0.0, 0.36, 0.75}) {
    plant.reset({0, 0, 0});
    const double tau = fraction * capacity_push;
    ASSERT_TRUE(plant.step({0, 0, 0.15}, {0, 0, tau}, 20.0));
    const double expected = p.spec.steady_velocity(0.15) * std::sqrt(1.0 - fraction);
    EXPECT_NEAR(plant.state(2).v_rad_s, expected, 1e-9 * expected) << fraction;
    EXPECT_NEAR(plant.state(2).load_pressure_pa, fraction * ps, 1e-6 * ps);
    EXPECT_FALSE(plant.state(2).stalled);
  }
  // Retracting against a pulling load uses the annulus.
  plant.reset({0, 0, 0});
  const double pull = -0.5 * ps * p.displacement_pull_m3_rad;
  ASSERT_TRUE(plant.step({0, 0, -0.15}, {0, 0, pull}, 20.0));
  EXPECT_NEAR(plant.state(2).v_rad_s, p.spec.steady_velocity(-0.15) * std::sqrt(0.5), 1e-9);
  // A load the cylinder cannot hold at the supply pressure: the joint does not move.
  plant.reset({0, 0, 0});
  const long before = plant.stall_steps();
  ASSERT_TRUE(plant.step({0, 0, 0.15}, {0, 0, 1.01 * capacity_push}, 5.0));
  EXPECT_EQ(plant.state(2).v_rad_s, 0.0);
  EXPECT_EQ(plant.state(2).q_rad, 0.0);
  EXPECT_TRUE(plant.state(2).stalled);
  EXPECT_EQ(plant.stall_steps() - before,
            5000 - static_cast<long>(p.delay_steps));  // once the valve opens
}

TEST(Plant, PumpCapacityLimitsTheSumOfTheFlows) {
  const kin::ArmHydraulics h = noise_free(hydraulics_of("olaf"));
  joint::Plant plant(h, 1, "olaf");
  // Fully open, every joint alone would need more than the pump gives in total.
  ASSERT_TRUE(plant.step({1.0, -1.0, 1.0}, {}, 20.0));
  double flow = 0.0;
  std::vector<double> ratio;
  for (int j = 0; j < 3; ++j) {
    flow += plant.state(j).flow_m3_s;
    const double open = j == 1 ? -1.0 : 1.0;
    ratio.push_back(plant.state(j).v_rad_s / plant.parameters(j).spec.steady_velocity(open));
  }
  EXPECT_NEAR(flow, h.pump_flow_m3_s, 1e-12);
  EXPECT_TRUE(plant.state(0).pump_saturated);
  EXPECT_LT(ratio[0], 1.0);
  EXPECT_NEAR(ratio[0], ratio[1], 1e-9);  // the same share for every joint
  EXPECT_NEAR(ratio[0], ratio[2], 1e-9);
  // The joint's own flow at full opening: displacement x velocity.
  EXPECT_NEAR(plant.state(0).flow_m3_s,
              plant.parameters(0).displacement_push_m3_rad * plant.state(0).v_rad_s, 1e-15);
  // A small opening stays below the capacity: no scaling.
  plant.reset({0, 0, 0});
  ASSERT_TRUE(plant.step({0.1, 0.0, 0.0}, {}, 20.0));
  EXPECT_FALSE(plant.state(0).pump_saturated);
  EXPECT_NEAR(plant.state(0).v_rad_s, plant.parameters(0).spec.steady_velocity(0.1), 1e-9);
}

TEST(Plant, StructuralModeRingsAtTableFrequencyWithItsDamping) {
  joint::Plant plant(noise_free(hydraulics_of("olaf")), 1, "olaf");
  const joint::JointPlantParameters& p = plant.parameters(2);
  // A valve pulse starts and stops the joint; its accelerations excite the mode.
  ASSERT_TRUE(plant.step({0, 0, 0.15}, {}, 0.6));
  ASSERT_TRUE(plant.step({0, 0, 0.0}, {}, 4.0));  // the joint at rest again (|a| ~ 0)
  EXPECT_LT(std::abs(plant.state(2).a_rad_s2), 1e-6);
  std::vector<double> crossings, peaks;
  double prev = plant.state(2).deflection_rad, peak = 0.0;
  for (int i = 0; i < 4000; ++i) {
    ASSERT_TRUE(plant.step({0, 0, 0}, {}, kPlantStepS));
    const double x = plant.state(2).deflection_rad;
    peak = std::max(peak, x);
    if (prev < 0.0 && x >= 0.0) {
      crossings.push_back(4.6 + (i + prev / (prev - x)) * kPlantStepS);
      if (crossings.size() > 1) peaks.push_back(peak);
      peak = 0.0;
    }
    prev = x;
  }
  ASSERT_GE(peaks.size(), 10u);
  const double z = p.spec.mode_damping_ratio, wm = p.mode_omega_rad_s;
  const double period = 2 * std::numbers::pi / (wm * std::sqrt(1 - z * z));
  const double measured =
      (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(measured, period, 1e-5 * period);
  // Successive peaks shrink by exp(-zeta wm T_d).
  const double decrement = std::exp(-z * wm * period);
  EXPECT_NEAR(peaks[5] / peaks[4], decrement, 2e-3);
  // Under a constant acceleration the deflection settles at -a / wm^2.
}

TEST(Plant, EncodersQuantizeAndAddTheirNoise) {
  kin::ArmHydraulics h = hydraulics_of("dcma");
  joint::Plant plant(h, 7, "dcma");
  plant.reset({0.123456, -0.2, 0.3});
  const double res = h.joints[0].encoder_resolution_rad, sigma = h.joints[0].encoder_noise_rad;
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double r = plant.read_encoders()[0];
    EXPECT_NEAR(r / res, std::round(r / res), 1e-9);
    sum += r - 0.123456;
    sum2 += (r - 0.123456) * (r - 0.123456);
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // Quantization adds res^2 / 12 to the variance.
  EXPECT_NEAR(sd, std::sqrt(sigma * sigma + res * res / 12.0), 0.03 * sd);
  EXPECT_NEAR(mean, 0.0, 0.1 * res);
  // Same seed, same readings.
  joint::Plant a(h, 9, "dcma"), b(h, 9, "dcma");
  EXPECT_EQ(a.read_encoders(), b.read_encoders());
}

TEST(Plant, StepRefusesPeriodsOffThePlantGridAndIsAllocationFree) {
  joint::Plant plant(hydraulics_of("olaf"), 1, "olaf");
  EXPECT_FALSE(plant.step({0.1, 0, 0}, {}, 0.0305));
  EXPECT_FALSE(plant.step({0.1, 0, 0}, {}, 0.0));
  EXPECT_FALSE(plant.step({0.1, 0, 0}, {}, std::nan("")));
  EXPECT_EQ(plant.state(0).q_rad, 0.0);
  const double nan = std::nan("");
  mla::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    if (!plant.step({0.1, nan, -0.2}, {1.0, nan, 0.0}, 0.03)) break;
    (void)plant.read_encoders();
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(plant.state(1).q_rad));
  EXPECT_GT(plant.state(0).q_rad, 0.0);
}

TEST(Plant, ArmLoadOfTheBalancedArmIsInertial) {
  const kin::ArmModel arm = kin::load_builtin_loading_arm("olaf");
  const joint::ArmLoad load(arm);
  const dyn::BaseMotion base;
  const JointArray q{0.1, 1.2, 1.0};
  // The counterweights balance the arm: no static torque on alpha and beta.
  const JointArray still = load.torques(q, {}, {}, 0.0, 0.0, base);
  EXPECT_LT(std::abs(still[1]), 1e-6);
  EXPECT_LT(std::abs(still[2]), 1e-6);
  // At rest, the torque is linear in the accelerations: tau(2 qdd) = 2 tau(qdd).
  const JointArray a1 = load.torques(q, {}, {0.1, 0.05, -0.08}, 0.0, 0.0, base);
  const JointArray a2 = load.torques(q, {}, {0.2, 0.10, -0.16}, 0.0, 0.0, base);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(a2[j] - still[j], 2.0 * (a1[j] - still[j]), 1e-9);
  EXPECT_GT(a1[0], 0.0);  // a positive slew acceleration needs a positive torque
  // The loads of the motions of Table 5.5 are far below the cylinders' capacity.
  const joint::Plant plant(*arm.hydraulics, 1, "olaf");
  const double capacity =
      arm.hydraulics->supply_pressure_pa * plant.parameters(0).displacement_pull_m3_rad;
  EXPECT_LT(std::abs(a1[0]), 0.1 * capacity);
}

}  // namespace
