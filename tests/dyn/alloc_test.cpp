// The real-time contract of mla::dyn: Newton-Euler, the split, the energies, the forward dynamics,
// the free joints' accelerations and the RK4 step are noexcept and allocate nothing (a counting
// operator new around every call, for the loading arms and the iiwa).
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "../alloc_counter.hpp"
#include "test_util.hpp"

namespace mla::dyn {
namespace {

#define any_model() std::declval<const Multibody&>()
#define any_x() std::declval<const Coordinates&>()
#define any_base() std::declval<const BaseMotion&>()

static_assert(noexcept(rnea(any_model(), any_x(), any_x(), any_x(), any_base())));
static_assert(noexcept(split(any_model(), any_x(), any_x(), any_base())));
static_assert(noexcept(body_poses(any_model(), any_x())));
static_assert(noexcept(kinetic_energy(any_model(), any_x(), any_x())));
static_assert(noexcept(potential_energy(any_model(), any_x(),
                                        std::declval<const Eigen::Vector3d&>())));
static_assert(noexcept(centre_of_mass(any_model(), any_x())));
static_assert(noexcept(forward_dynamics(any_model(), any_x(), any_x(), any_x(), any_base())));
static_assert(noexcept(free_accelerations(any_model(), any_x(), any_x(), any_x(), any_base())));
static_assert(noexcept(style80_period_s(any_model(), any_x())));
static_assert(noexcept(coordinates_from_readings(kin::JointReadings{}, kin::FlngAttitude{})));
static_assert(noexcept(readings_from_coordinates(any_x(), kin::FlngAttitude{})));
static_assert(noexcept(base_motion_from_arm_foot(std::declval<const sea::FrameMotion&>())));
#undef any_model
#undef any_x
#undef any_base

struct Prescribe {
  PrescribedMotion operator()(double t) const noexcept {
    PrescribedMotion p{q, qd, qdd, base};
    for (int k = 0; k < q.size(); ++k) {
      p.q[k] += qd[k] * t;  // some motion of the driven joints
    }
    return p;
  }
  Coordinates q, qd, qdd;
  BaseMotion base;
};

TEST(DynAllocations, RealTimePathsAllocateNothing) {
  core::Random rng(501);
  for (const char* name : {"dcma", "olaf", "iiwa"}) {
    const Multibody m = test::arm_model(name);
    Multibody all_free = m;
    for (int k = 0; k < m.coordinate_count; ++k) all_free.free[static_cast<std::size_t>(k)] = true;
    const int n = m.coordinate_count;
    const Coordinates q = test::random_coordinates(rng, n, 1.0);
    const Coordinates qd = test::random_coordinates(rng, n, 1.0);
    const Coordinates qdd = test::random_coordinates(rng, n, 1.0);
    const BaseMotion base = test::random_base(rng);
    const Prescribe prescribe{q, qd, qdd, base};
    static_assert(noexcept(rk4_free_step(m, 0.0, 1e-3, std::declval<Coordinates&>(),
                                         std::declval<Coordinates&>(), prescribe)));
    double sink = 0.0;
    Coordinates x = q, xd = qd;
    long count = 0;
    {
      ::mla::test::AllocationScope scope;
      for (int rep = 0; rep < 3; ++rep) {
        sink += rnea(m, q, qd, qdd, base).sum();
        const DynamicsSplit s = split(m, q, qd, base);
        sink += s.M.sum() + s.V.sum() + s.G.sum() + s.B.sum();
        sink += forward_dynamics(m, q, qd, qdd, base).sum();
        sink += free_accelerations(m, q, qd, qdd, base).sum();
        sink += free_accelerations(all_free, q, qd, qdd, base).sum();
        sink += kinetic_energy(m, q, qd) + potential_energy(m, q, base.gravity_m_s2);
        sink += centre_of_mass(m, q).sum() + body_poses(m, q).X_0tool.translation().sum();
        rk4_free_step(m, 0.0, 1e-3, x, xd, prescribe);
        rk4_free_step(all_free, 0.0, 1e-3, x, xd, prescribe);
        if (n == kLoadingArmCoordinates && m.name != "iiwa") {
          sink += style80_period_s(m, q);
          const kin::FlngAttitude att{0.01, -0.02, 0.3};
          sink +=
              readings_from_coordinates(coordinates_from_readings(kin::JointReadings{}, att), att)
                  .alpha_rad;
        }
        sink += base_motion_from_arm_foot(sea::FrameMotion{}).gravity_m_s2.z();
      }
      count = scope.count();
    }
    EXPECT_EQ(count, 0) << name;
    EXPECT_TRUE(std::isfinite(sink)) << name;
    EXPECT_TRUE(x.allFinite() && xd.allFinite()) << name;
  }
}

// The counter counts: a std::vector allocates inside the scope.
TEST(DynAllocations, TheCounterSeesAnAllocation) {
  long count = 0;
  {
    ::mla::test::AllocationScope scope;
    std::vector<double> v(100, 1.0);
    EXPECT_EQ(v.size(), 100U);
    count = scope.count();
  }
  EXPECT_GE(count, 1);
}

}  // namespace
}  // namespace mla::dyn
