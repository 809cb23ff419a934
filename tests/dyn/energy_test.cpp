// An unactuated, undamped arm on a fixed base keeps its energy (kinetic_energy +
// potential_energy) when every coordinate is free and rk4_free_step integrates it: RK4 at 1 ms
// over 10 s, for the OLAF and the iiwa.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_util.hpp"

namespace mla::dyn {
namespace {

// An unactuated, undamped arm on a fixed base keeps its energy: every coordinate free, RK4 at
// 1 ms over 10 s. The drift is relative to the largest kinetic energy of the run (the energy in
// play; the potential energy's zero is arbitrary).
double energy_drift(const Multibody& arm, Coordinates q, Coordinates qd, double* relative_to_E,
                    double h = 1e-3, double duration_s = 10.0) {
  Multibody m = arm;
  for (int k = 0; k < m.coordinate_count; ++k) {
    m.free[static_cast<std::size_t>(k)] = true;
    m.free_damping_nms_rad[static_cast<std::size_t>(k)] = 0.0;
  }
  const BaseMotion level;
  const int n = m.coordinate_count;
  const auto prescribed = [&](double) {
    return PrescribedMotion{Coordinates::Zero(n), Coordinates::Zero(n), Coordinates::Zero(n),
                            level};
  };
  const auto energy = [&]() {
    return kinetic_energy(m, q, qd) + potential_energy(m, q, level.gravity_m_s2);
  };
  const double E0 = energy();
  double max_dE = 0.0, max_T = 0.0;
  const int steps = static_cast<int>(std::lround(duration_s / h));
  for (int step = 0; step < steps; ++step) {
    rk4_free_step(m, step * h, h, q, qd, prescribed);
    max_dE = std::max(max_dE, std::abs(energy() - E0));
    max_T = std::max(max_T, kinetic_energy(m, q, qd));
  }
  *relative_to_E = max_dE / std::abs(E0);
  return max_dE / max_T;
}

TEST(DynEnergy, UnactuatedArmsKeepTheirEnergy) {
  {
    Coordinates q(5), qd(5);
    q << 0.0, 0.8, 0.5, 0.2, 0.0;
    qd << 0.05, 0.1, -0.1, 0.3, 0.2;
    double rel_E = 0.0;
    const double drift = energy_drift(test::arm_model("olaf"), q, qd, &rel_E);
    EXPECT_LT(drift, 1e-8);
    std::printf("olaf: energy drift over 10 s %.3g of the kinetic energy (%.3g of |E|)\n", drift,
                rel_E);
  }
  {
    // The iiwa swinging about its hanging configuration (link 2 folded down).
    const Multibody iiwa = test::arm_model("iiwa");
    Coordinates q = Coordinates::Zero(7);
    q[1] = 3.0;
    const Coordinates qd = Coordinates::Constant(7, 0.3);
    double rel_E = 0.0;
    const double drift = energy_drift(iiwa, q, qd, &rel_E);
    EXPECT_LT(drift, 1e-8);
    std::printf("iiwa: energy drift over 10 s %.3g of the kinetic energy (%.3g of |E|)\n", drift,
                rel_E);
  }
}

// Falling from its home configuration the free iiwa tumbles chaotically and fast; RK4 at 1 ms then
// drifts (by about 4e-7 of its kinetic energy over 10 s), and the drift is the integrator's: it
// shrinks as h^4 (a missing or spurious force in the model would leave a drift that does not
// vanish).
TEST(DynEnergy, TheDriftOfAFastTumbleIsTheIntegratorsOwn) {
  const kin::SerialArmModel arm = kin::load_builtin_serial_arm("iiwa");
  const Multibody iiwa = serial_multibody(arm);
  const Coordinates qd = Coordinates::Constant(7, 0.3);
  double rel_E = 0.0;
  const double coarse = energy_drift(iiwa, arm.home, qd, &rel_E, 2e-3, 2.0);
  const double fine = energy_drift(iiwa, arm.home, qd, &rel_E, 1e-3, 2.0);
  EXPECT_GT(coarse / fine, 8.0);
  EXPECT_LT(fine, 1e-6);
  std::printf(
      "iiwa tumbling from home, 2 s: energy drift %.3g at 2 ms, %.3g at 1 ms (ratio %.1f; h^4: "
      "16)\n",
      coarse, fine, coarse / fine);
}

}  // namespace
}  // namespace mla::dyn
