// Time-optimality of generate_time_optimal against an independent numerical oracle, known
// closed forms, and the properties every trajectory must have.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "mla/otg/generator.hpp"
#include "test_support.hpp"
#include "time_optimal_oracle.hpp"

namespace mla::otg {
namespace {

using testing::Case;
using testing::expect_valid;
using testing::random_case;
using testing::scaled;

using testing::Oracle;
using testing::oracle;

double worst_relative_gap(bool symmetric, int cases, std::uint64_t seed) {
  core::Random rng(seed);
  double worst = 0.0;
  int failures = 0;
  for (int i = 0; i < cases; ++i) {
    const Case c = random_case(rng, symmetric);
    Trajectory traj;
    const Status status = generate_time_optimal(c.start, c.target, c.limits, traj);
    EXPECT_TRUE(status.ok()) << describe(status);
    const Oracle o = oracle(c);
    const double gap = (traj.duration() - o.duration) / o.duration;
    worst = std::max(worst, std::fabs(gap));
    if (std::fabs(gap) > 1e-9 && ++failures <= 5) {
      ADD_FAILURE() << "case " << i << ": duration " << traj.duration() << " oracle "
                    << o.duration << " type " << to_string(traj.info().type) << " start ("
                    << c.start.p << ", " << c.start.v << ", " << c.start.a << ") target "
                    << c.target << " limits v " << c.limits.v_max << " a " << c.limits.a_max
                    << " d " << c.limits.d_max << " j " << c.limits.j_max;
    }
    if (failures <= 5) expect_valid(traj, c.start, c.target, c.limits);
  }
  return worst;
}

TEST(TimeOptimal, MatchesOracleSymmetricLimits) {
  const int cases = scaled(100000);
  const double worst = worst_relative_gap(true, cases, 20261212);
  std::printf("symmetric limits: %d cases, worst relative duration difference %.3g\n", cases,
              worst);
  EXPECT_LE(worst, 1e-9);
}

TEST(TimeOptimal, MatchesOracleAsymmetricLimits) {
  const int cases = scaled(20000);
  const double worst = worst_relative_gap(false, cases, 4242);
  std::printf("asymmetric limits: %d cases, worst relative duration difference %.3g\n", cases,
              worst);
  EXPECT_LE(worst, 1e-9);
}

// Rest-to-rest double-S closed forms (e.g. Biagiotti & Melchiorri, Trajectory Planning for
// Automatic Machines and Robots, 2008, Sec. 3.4).
TEST(TimeOptimal, RestToRestClosedForms) {
  const Limits l{2.0, 4.0, 4.0, 20.0};
  // v_max and a_max reached: T = d/v + v/a + a/j.
  for (double d : {5.0, 10.0, 100.0}) {
    Trajectory t;
    ASSERT_TRUE(generate_time_optimal({0, 0, 0}, d, l, t).ok());
    EXPECT_NEAR(t.duration(), d / l.v_max + l.v_max / l.a_max + l.a_max / l.j_max, 1e-12 * d);
    EXPECT_EQ(t.info().type, ProfileType::TypeI);
  }
  // a_max not reached (short move, v never reaches a^2/j): T = 4 (d / (2 j))^(1/3).
  {
    const double d = 0.01;
    Trajectory t;
    ASSERT_TRUE(generate_time_optimal({0, 0, 0}, d, l, t).ok());
    EXPECT_NEAR(t.duration(), 4.0 * std::cbrt(d / (2.0 * l.j_max)), 1e-12);
    EXPECT_EQ(t.info().type, ProfileType::TypeIVc);
  }
  // a_max reached, v_max not: T = a/j + sqrt((a/j)^2 + 4 d / a).
  {
    const double d = 0.8;
    Trajectory t;
    ASSERT_TRUE(generate_time_optimal({0, 0, 0}, d, l, t).ok());
    const double ta = l.a_max / l.j_max;
    EXPECT_NEAR(t.duration(), ta + std::sqrt(ta * ta + 4.0 * d / l.a_max), 1e-12);
    EXPECT_EQ(t.info().type, ProfileType::TypeII);
  }
}

// The thesis' Fig. 4.3 example: set-point 0.1 m, vm = 1 m/s, v0 = 0.4 m/s, am = dm = 16 m/s^2,
// jm = 250 m/s^3; the jerk time am/jm = 0.064 s.
TEST(TimeOptimal, ThesisFigure43Example) {
  const Limits l{1.0, 16.0, 16.0, 250.0};
  const State start{0.0, 0.4, 0.0};
  Trajectory t;
  ASSERT_TRUE(generate_time_optimal(start, 0.1, l, t).ok());
  expect_valid(t, start, 0.1, l);
  Case c{start, 0.1, l};
  EXPECT_NEAR(t.duration(), oracle(c, 4000).duration, 1e-12);
  EXPECT_LT(t.duration(), 0.3);  // the time-fixed variant of the figure lasts 0.25 s
}

TEST(TimeOptimal, SignChangeDuringFirstJerkPhase) {
  // Moving forward while braking hard; the target lies just beyond the full-stop point but
  // before the point reached by ramping the deceleration to zero first.
  const Limits l{1.0, 2.0, 2.0, 4.0};
  const State start{0.0, 0.8, -1.5};
  const double q_stop = stop_position(start, l);
  Trajectory ramp_first;
  ASSERT_TRUE(generate_time_optimal(start, q_stop + 0.01, l, ramp_first).ok());
  EXPECT_EQ(ramp_first.info().type, ProfileType::SignChange);
  EXPECT_GT(ramp_first.info().sign_change_s, 0.0);
  EXPECT_LT(ramp_first.info().sign_change_s, 1.5 / 4.0);
  expect_valid(ramp_first, start, q_stop + 0.01, l);
  Case c{start, q_stop + 0.01, l};
  EXPECT_NEAR(ramp_first.duration(), oracle(c, 4000).duration, 1e-12);
}

TEST(TimeOptimal, AtRestOnTarget) {
  Trajectory t;
  ASSERT_TRUE(generate_time_optimal({1.5, 0, 0}, 1.5, {1, 1, 1, 1}, t).ok());
  EXPECT_EQ(t.duration(), 0.0);
  EXPECT_EQ(t.info().type, ProfileType::AtRest);
  EXPECT_EQ(t.at(3.0).p, 1.5);
}

}  // namespace
}  // namespace mla::otg

// A profile that does not fit the fixed storage is flagged, never silently truncated: the
// generators report CapacityExceeded rather than emit a trajectory that misses its target.
#include "../../src/otg/profile_parts.hpp"

namespace mla::otg {
namespace {

TEST(Pieces, OverflowIsFlaggedNotDropped) {
  detail::Pieces pieces;
  for (int i = 0; i < 12; ++i) pieces.add(0.1, 1.0);
  EXPECT_FALSE(pieces.overflowed);
  pieces.add(0.0, 1.0);  // a zero-length piece is no piece
  EXPECT_FALSE(pieces.overflowed);
  pieces.add(0.1, -1.0);
  EXPECT_TRUE(pieces.overflowed);
  EXPECT_EQ(pieces.count, 12);
  detail::Pieces other;
  other.add(0.2, 1.0);
  detail::Pieces full = pieces;
  full.overflowed = false;
  full.append(other);
  EXPECT_TRUE(full.overflowed);
}

}  // namespace
}  // namespace mla::otg
