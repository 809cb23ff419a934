// The clearance geometry (mla/sim/clearance.hpp) against independent references: dense sampling
// of the primitives (segments, box surfaces, capsule axes with the point-box distance by
// clamping), closed forms, symmetry and rigid-motion invariance, the arm's parking and flanging
// poses, a naive evaluation of every pair, and the arm files' `collision:` section.
#include "mla/sim/clearance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "../alloc_counter.hpp"
#include "../test_scale.hpp"
#include "mla/core/random.hpp"
#include "mla/kin/arm_file.hpp"

namespace mla::sim {
namespace {

using Eigen::Vector3d;
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

Vector3d random_vector(core::Random& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

Eigen::Matrix3d random_rotation(core::Random& rng) {
  Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1),
                       rng.uniform(-1, 1));
  return q.normalized().toRotationMatrix();
}

// ----- References -----

// Point-to-segment-samples brute force for two segments: n x n samples of both.
double brute_segment_segment(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                             const Vector3d& q1, int n) {
  double best = kInf;
  for (int i = 0; i <= n; ++i) {
    const Vector3d p = p0 + (p1 - p0) * (static_cast<double>(i) / n);
    for (int j = 0; j <= n; ++j) {
      const Vector3d q = q0 + (q1 - q0) * (static_cast<double>(j) / n);
      best = std::min(best, (p - q).squaredNorm());
    }
  }
  return std::sqrt(best);
}

// Signed distance of a point to a box by its definition in the box frame: outside, the distance
// to the clamped point; inside, minus the distance to the nearest face plane.
double reference_point_box(const Vector3d& p, const OrientedBox& b) {
  const Vector3d q = b.rotation.transpose() * (p - b.center_m);
  const Vector3d& h = b.half_extents_m;
  Vector3d c;
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    c[i] = std::max(-h[i], std::min(h[i], q[i]));
    if (std::abs(q[i]) > h[i]) inside = false;
  }
  if (!inside) return (q - c).norm();
  double m = kInf;
  for (int i = 0; i < 3; ++i) m = std::min(m, h[i] - std::abs(q[i]));
  return -m;
}

// Brute-force capsule-box signed distance: the capsule's axis sampled at n + 1 points. Separated
// or the axis outside: min over the samples of the point-box distance, minus the radius. The
// axis inside: minus (radius + the deepest sample's depth).
double brute_capsule_box(const Capsule& c, const OrientedBox& b, int n) {
  double best = kInf;
  for (int i = 0; i <= n; ++i) {
    const Vector3d p = c.a_m + (c.b_m - c.a_m) * (static_cast<double>(i) / n);
    best = std::min(best, reference_point_box(p, b));
  }
  return best - c.radius_m;
}

// Brute-force point-box distance from dense samples of the box surface (spacing <= step).
double brute_point_box_surface(const Vector3d& p, const OrientedBox& b, double step) {
  const Vector3d q = b.rotation.transpose() * (p - b.center_m);
  const Vector3d& h = b.half_extents_m;
  double best = kInf;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = std::max(1, static_cast<int>(std::ceil(2 * h[u] / step)));
    const int nv = std::max(1, static_cast<int>(std::ceil(2 * h[v] / step)));
    for (double side : {-1.0, 1.0}) {
      for (int i = 0; i <= nu; ++i) {
        for (int j = 0; j <= nv; ++j) {
          Vector3d s;
          s[axis] = side * h[axis];
          s[u] = -h[u] + 2 * h[u] * i / nu;
          s[v] = -h[v] + 2 * h[v] * j / nv;
          best = std::min(best, (s - q).squaredNorm());
        }
      }
    }
  }
  return std::sqrt(best);
}

// ----- Primitives: brute force -----

TEST(Clearance, SegmentSegmentMatchesBruteForce) {
  core::Random rng(20261217);
  const long cases = 30 * test::scale();
  double worst = 0.0;
  for (long k = 0; k < cases; ++k) {
    Vector3d p0 = random_vector(rng, -0.5, 0.5), p1 = random_vector(rng, -0.5, 0.5);
    Vector3d q0 = random_vector(rng, -0.5, 0.5), q1 = random_vector(rng, -0.5, 0.5);
    if (k % 5 == 1) q1 = q0 + 0.7 * (p1 - p0) + Vector3d(0, 0, 1e-9);  // (near) parallel
    if (k % 5 == 2) q1 = q0 - 1.3 * (p1 - p0);                          // exactly parallel
    if (k % 5 == 3) p1 = p0;                                            // a point
    if (k % 10 == 4) q1 = q0;                                           // a point
    const Proximity p = segment_segment(p0, p1, q0, q1);
    const double ref = brute_segment_segment(p0, p1, q0, q1, 800);
    // Spacing <= 1.8 mm on both: the sampled minimum exceeds the true one by < 1.3 mm.
    EXPECT_LE(p.distance_m, ref + 1e-9) << k;
    EXPECT_NEAR(p.distance_m, ref, 1.3e-3) << k;
    EXPECT_NEAR((p.point_a_m - p.point_b_m).norm(), p.distance_m, 1e-12) << k;
    worst = std::max(worst, std::abs(p.distance_m - ref));
  }
  std::printf("segment-segment: largest difference to the brute force %.3g m (%ld cases)\n", worst,
              cases);
}

TEST(Clearance, PointBoxMatchesSurfaceSampling) {
  core::Random rng(7);
  const long cases = 12 * test::scale();
  double worst = 0.0;
  for (long k = 0; k < cases; ++k) {
    OrientedBox b{random_vector(rng, -1, 1), random_rotation(rng), random_vector(rng, 0.02, 0.3)};
    if (k % 6 == 5) b.half_extents_m.z() = 0.0;  // a flat box
    const Vector3d p = b.center_m + random_vector(rng, -0.5, 0.5);
    Vector3d closest;
    const double d = point_box_signed_distance(p, b, &closest);
    const double surface = brute_point_box_surface(p, b, 1e-3);
    // Inside or outside, |d| is the distance to the surface; the sign tells which.
    EXPECT_NEAR(std::abs(d), surface, 1e-3) << k;
    EXPECT_LE(std::abs(d), surface + 1e-12) << k;
    EXPECT_NEAR(d, reference_point_box(p, b), 1e-12) << k;
    EXPECT_NEAR((closest - p).norm(), std::abs(d), 1e-12) << k;
    EXPECT_NEAR(reference_point_box(closest, b), 0.0, 1e-12) << k;
    worst = std::max(worst, std::abs(std::abs(d) - surface));
  }
  std::printf("point-box: largest difference to the sampled surface %.3g m (%ld cases)\n", worst,
              cases);
}

TEST(Clearance, CapsuleBoxMatchesBruteForce) {
  core::Random rng(42);
  const long cases = 300 * test::scale();
  int separated = 0, shallow = 0, axis_inside = 0;
  double worst = 0.0;
  for (long k = 0; k < cases; ++k) {
    const OrientedBox b{random_vector(rng, -2, 2), random_rotation(rng),
                        random_vector(rng, k % 7 == 0 ? 0.0 : 0.05, 1.0)};
    const double spread = (k % 3 == 0) ? 0.8 : 2.5;
    Capsule c{b.center_m + random_vector(rng, -spread, spread),
              b.center_m + random_vector(rng, -spread, spread), rng.uniform(0.0, 0.4)};
    if (k % 11 == 0) c.b_m = c.a_m;  // a sphere
    const Proximity p = capsule_box(c, b);
    const double len = (c.b_m - c.a_m).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / 2e-4)));
    const double ref = brute_capsule_box(c, b, n);
    // Every axis point lies within 0.1 mm of a sample, and the distance (or the depth inside)
    // changes by at most 1 m per metre along the axis: the brute force is 0.1 mm-exact.
    EXPECT_NEAR(p.distance_m, ref, 1.2e-4) << k;
    EXPECT_LE(p.distance_m, ref + 1e-9) << k;
    // Witnesses: as far apart as |distance|, one on the box surface, one on the capsule surface.
    EXPECT_NEAR((p.point_a_m - p.point_b_m).norm(), std::abs(p.distance_m), 1e-9) << k;
    EXPECT_NEAR(reference_point_box(p.point_b_m, b), 0.0, 1e-9) << k;
    // The capsule's witness: on its surface; once its axis is inside the box, the axis' deepest
    // point pushed by the radius away from the nearest face (inside the capsule).
    const double from_axis = segment_segment(c.a_m, c.b_m, p.point_a_m, p.point_a_m).distance_m;
    if (p.distance_m > -c.radius_m) {
      EXPECT_NEAR(from_axis, c.radius_m, 1e-9) << k;
    } else {
      EXPECT_LE(from_axis, c.radius_m + 1e-9) << k;
    }
    worst = std::max(worst, std::abs(p.distance_m - ref));
    if (p.distance_m > 0) ++separated;
    else if (p.distance_m > -c.radius_m) ++shallow;
    else ++axis_inside;
  }
  std::printf("capsule-box: largest difference to the brute force %.3g m (%ld cases: %d separated, "
              "%d shallow, %d axis inside)\n",
              worst, cases, separated, shallow, axis_inside);
  // Every branch was exercised.
  EXPECT_GT(separated, cases / 10);
  EXPECT_GT(shallow, cases / 50);
  EXPECT_GT(axis_inside, cases / 10);
}

// ----- Primitives: closed forms -----

TEST(Clearance, SegmentClosedForms) {
  // Parallel segments 0.3 m apart, overlapping along their length: 0.3.
  EXPECT_DOUBLE_EQ(segment_segment({0, 0, 0}, {2, 0, 0}, {1, 0.3, 0}, {5, 0.3, 0}).distance_m, 0.3);
  // Parallel, collinear with a 0.5 m gap; and anti-parallel with a lateral offset.
  EXPECT_DOUBLE_EQ(segment_segment({0, 0, 0}, {1, 0, 0}, {1.5, 0, 0}, {3, 0, 0}).distance_m, 0.5);
  EXPECT_NEAR(segment_segment({0, 0, 0}, {1, 0, 0}, {4, 0.4, 0}, {2, 0.4, 0}).distance_m,
              std::hypot(1.0, 0.4), 1e-15);
  // Crossing: 0; skew and perpendicular, one 0.7 m above the other: 0.7.
  EXPECT_DOUBLE_EQ(segment_segment({-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}).distance_m, 0.0);
  const Proximity skew = segment_segment({-1, 0, 0}, {1, 0, 0}, {0.2, -1, 0.7}, {0.2, 1, 0.7});
  EXPECT_DOUBLE_EQ(skew.distance_m, 0.7);
  EXPECT_TRUE(skew.point_a_m.isApprox(Vector3d(0.2, 0, 0)));
  // A point and a segment; two points.
  EXPECT_DOUBLE_EQ(segment_segment({0, 2, 0}, {0, 2, 0}, {-1, 0, 0}, {1, 0, 0}).distance_m, 2.0);
  EXPECT_DOUBLE_EQ(segment_segment({0, 0, 0}, {0, 0, 0}, {3, 4, 0}, {3, 4, 0}).distance_m, 5.0);
  // Capsules: axis distance minus both radii; crossing axes give -(r1 + r2).
  EXPECT_NEAR(capsule_capsule({{0, 0, 0}, {2, 0, 0}, 0.1}, {{1, 0.5, 0}, {1, 0.5, 3}, 0.15})
                  .distance_m,
              0.25, 1e-15);
  EXPECT_DOUBLE_EQ(capsule_capsule({{-1, 0, 0}, {1, 0, 0}, 0.1}, {{0, -1, 0}, {0, 1, 0}, 0.2})
                       .distance_m,
                   -0.3);
}

TEST(Clearance, CapsuleBoxClosedForms) {
  const OrientedBox b{{0, 0, 0}, Eigen::Matrix3d::Identity(), {1.0, 0.5, 0.25}};
  // Over the top face, parallel to it, 0.4 m above: 0.4 - radius.
  EXPECT_NEAR(capsule_box({{-0.5, 0, 0.65}, {0.5, 0.1, 0.65}, 0.1}, b).distance_m, 0.3, 1e-15);
  // Along an edge (x), 0.3 m off it diagonally in (y, z): 0.3 - r, the witness on the edge.
  const double s = 0.3 / std::sqrt(2.0);
  const Proximity edge = capsule_box({{-3, 0.5 + s, 0.25 + s}, {3, 0.5 + s, 0.25 + s}, 0.05}, b);
  EXPECT_NEAR(edge.distance_m, 0.25, 1e-15);
  EXPECT_NEAR(edge.point_b_m.y(), 0.5, 1e-15);
  EXPECT_NEAR(edge.point_b_m.z(), 0.25, 1e-15);
  // Pointing at a corner from the diagonal: sqrt(3) a - r.
  const Vector3d corner(1.0, 0.5, 0.25), diag = Vector3d(1, 1, 1).normalized();
  const Proximity cp = capsule_box({corner + 0.2 * diag, corner + 2.0 * diag, 0.05}, b);
  EXPECT_NEAR(cp.distance_m, 0.15, 1e-15);
  EXPECT_TRUE(cp.point_b_m.isApprox(corner, 1e-15));
  // Shallow overlap of the top face (axis 0.05 m above it, radius 0.1): -0.05, exact.
  EXPECT_NEAR(capsule_box({{-0.5, 0, 0.3}, {0.5, 0, 0.3}, 0.1}, b).distance_m, -0.05, 1e-15);
  // The axis through the box centre along y: deepest point depth 0.25 (the z faces): -(r + 0.25).
  EXPECT_NEAR(capsule_box({{0, -2, 0}, {0, 2, 0}, 0.1}, b).distance_m, -0.35, 1e-15);
  // A point inside: minus the distance to the nearest face.
  EXPECT_NEAR(point_box_signed_distance({0.9, 0.1, 0.0}, b), -0.1, 1e-15);
  EXPECT_NEAR(point_box_signed_distance({0.0, 0.0, 0.0}, b), -0.25, 1e-15);
  EXPECT_NEAR(point_box_signed_distance({2.0, 0.0, 0.0}, b), 1.0, 1e-15);
  EXPECT_NEAR(point_box_signed_distance({2.0, 1.5, 0.25}, b), std::sqrt(2.0), 1e-15);
}

TEST(Clearance, SymmetricAndInvariantUnderRigidMotion) {
  core::Random rng(99);
  const long cases = 200 * test::scale();
  for (long k = 0; k < cases; ++k) {
    const Capsule a{random_vector(rng, -1, 1), random_vector(rng, -1, 1), rng.uniform(0, 0.3)};
    const Capsule c{random_vector(rng, -1, 1), random_vector(rng, -1, 1), rng.uniform(0, 0.3)};
    const OrientedBox b{random_vector(rng, -1, 1), random_rotation(rng),
                        random_vector(rng, 0.05, 0.8)};
    // Symmetry: the order of the solids and of a capsule's ends.
    EXPECT_NEAR(capsule_capsule(a, c).distance_m, capsule_capsule(c, a).distance_m, 1e-12);
    EXPECT_NEAR(capsule_capsule(a, c).distance_m,
                capsule_capsule({a.b_m, a.a_m, a.radius_m}, c).distance_m, 1e-12);
    EXPECT_NEAR(capsule_box(a, b).distance_m, capsule_box({a.b_m, a.a_m, a.radius_m}, b).distance_m,
                1e-12);
    // A rigid motion of both solids changes nothing.
    const Eigen::Matrix3d R = random_rotation(rng);
    const Vector3d t = random_vector(rng, -50, 50);
    const auto move = [&](const Capsule& x) {
      return Capsule{R * x.a_m + t, R * x.b_m + t, x.radius_m};
    };
    const OrientedBox mb{R * b.center_m + t, R * b.rotation, b.half_extents_m};
    EXPECT_NEAR(capsule_capsule(move(a), move(c)).distance_m, capsule_capsule(a, c).distance_m,
                1e-11);
    const Proximity p = capsule_box(a, b), mp = capsule_box(move(a), mb);
    EXPECT_NEAR(mp.distance_m, p.distance_m, 1e-11);
    EXPECT_TRUE(mp.point_b_m.isApprox(R * p.point_b_m + t, 1e-9) || p.distance_m <= 0.0);
  }
}

// ----- The arm and the installation -----

kin::ArmModel arm(const char* name) { return kin::load_builtin_loading_arm(name); }

Eigen::Isometry3d manifold_at(const Vector3d& p_0m, double heading_rad = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(heading_rad, Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p_0m;
  return X;
}

TEST(Clearance, ParkingIsClearOnBothArms) {
  for (const char* name : {"dcma", "olaf"}) {
    const kin::ArmModel a = arm(name);
    const ArmCollisionModel model(a);
    const InstallationGeometry inst = reference_installation(a.scale);
    // The manifold at the centre of the flanging area (the scenarios), and where the reference
    // side-by-side layout puts it at rest: (0, -10, -6) m at full scale.
    for (const Vector3d& p : {a.flanging_area.center_m(), Vector3d(Vector3d(0, -10, -6) * a.scale)}) {
      const ClearanceReport r = evaluate(model, inst, a.parking, {}, manifold_at(p));
      std::printf("%s parked, manifold (%.2f, %.2f, %.2f): flng %.3f m, lngc %.3f m, arm no-go "
                  "%.3f m, coupler-flange %.3f m, coupler no-go %.3f m, minimum %.3f m (%s - %s)\n",
                  name, p.x(), p.y(), p.z(), r.flng_m, r.lngc_m, r.arm_no_go_m,
                  r.coupler_flange_m, r.coupler_no_go_m, r.minimum_m, to_string(r.minimum_part),
                  to_string(r.minimum_obstacle));
      // Parked, the arm stands clear of everything by more than 2 m at full scale.
      EXPECT_GT(r.minimum_m, 2.0 * a.scale) << name;
      EXPECT_GT(r.coupler_flange_m, 2.0 * a.scale) << name;
      EXPECT_FALSE(r.coupler_in_no_go) << name;
      EXPECT_NEAR((r.minimum_arm_point_0_m - r.minimum_obstacle_point_0_m).norm(), r.minimum_m,
                  1e-9);
    }
  }
}

TEST(Clearance, FlangingTouchesTheFlangeAndPursuitKeepsDp) {
  for (const char* name : {"dcma", "olaf"}) {
    const kin::ArmModel a = arm(name);
    const ArmCollisionModel model(a);
    const InstallationGeometry inst = reference_installation(a.scale);
    for (double heading_deg : {-10.0, 0.0, 12.0}) {
      const Eigen::Isometry3d X_0m = manifold_at(a.flanging_area.center_m(), heading_deg * kDeg);
      // Flanging: R_c = R_m, the coupler's cap tangent to the flange face at its centre.
      const kin::IkResult ik = kin::inverse_kinematics(a, X_0m, {});
      ASSERT_TRUE(ik.ok()) << ik.message.data();
      const ClearanceReport r = evaluate(model, inst, ik.physical().readings, {}, X_0m);
      EXPECT_NEAR(r.coupler_flange_m, 0.0, 1e-9) << name;
      EXPECT_TRUE(r.coupler_in_no_go) << name;
      EXPECT_GT(r.minimum_m, 0.0) << name << " " << to_string(r.minimum_part) << " - "
                                  << to_string(r.minimum_obstacle);
      EXPECT_GT(r.arm_no_go_m, 0.0) << name;
      // Pursuit at d_p: the coupler d_p in front of the face, d_p - depth from the no-go volume.
      const double d_p = 1.0 * a.scale;
      const kin::IkResult ikp =
          kin::inverse_kinematics(a, kin::target_in_front_of_manifold(X_0m, d_p), {});
      ASSERT_TRUE(ikp.ok()) << ikp.message.data();
      const ClearanceReport rp = evaluate(model, inst, ikp.physical().readings, {}, X_0m);
      // (X_t = X_m + d_p y_0: d_p cos(heading) along y_m.)
      const double ahead = d_p * std::cos(heading_deg * kDeg);
      EXPECT_NEAR(rp.coupler_flange_m, ahead, 1e-9) << name;
      EXPECT_NEAR(rp.coupler_no_go_m, ahead - 0.5 * a.scale, 1e-9) << name;
      EXPECT_FALSE(rp.coupler_in_no_go);
    }
  }
}

// Every pair evaluated naively (no pruning), in R_0 with the boxes moved by X_0m.
TEST(Clearance, EvaluateEqualsEveryPairAndDoesNotAllocate) {
  core::Random rng(5);
  for (const char* name : {"dcma", "olaf"}) {
    const kin::ArmModel a = arm(name);
    const ArmCollisionModel model(a);
    const InstallationGeometry inst = reference_installation(a.scale);
    const long cases = 300 * test::scale();
    int touching = 0;
    for (long k = 0; k < cases; ++k) {
      kin::JointReadings q;
      for (int j = 0; j < kin::kArmJointCount; ++j) {
        q[j] = rng.uniform(a.joints[static_cast<std::size_t>(j)].min_rad,
                           a.joints[static_cast<std::size_t>(j)].max_rad);
      }
      const kin::FlngAttitude att{rng.uniform(-3, 3) * kDeg, rng.uniform(-3, 3) * kDeg, 0.0};
      Vector3d p;
      for (int i = 0; i < 3; ++i) p[i] = rng.uniform(a.flanging_area.min_m[i], a.flanging_area.max_m[i]);
      Eigen::Isometry3d X_0m = manifold_at(p, rng.uniform(-15, 15) * kDeg);
      X_0m.rotate(Eigen::AngleAxisd(rng.uniform(-3, 3) * kDeg, Vector3d::UnitX()));
      const ClearanceReport r = evaluate(model, inst, q, att, X_0m);
      const auto caps = model.capsules(q, att);
      double flng = kInf, lngc = kInf, arm_no_go = kInf, flange = kInf, no_go = kInf,
             pipework = kInf;
      for (int i = 0; i < kArmPartCount; ++i) {
        for (int o = 0; o < kObstacleCount; ++o) {
          if (!inst.present[static_cast<std::size_t>(o)]) continue;
          OrientedBox b = inst.boxes[static_cast<std::size_t>(o)];
          if (obstacle_in_manifold_frame(static_cast<Obstacle>(o))) {
            b = {X_0m * b.center_m, X_0m.linear() * b.rotation, b.half_extents_m};
          }
          const double d = capsule_box(caps[static_cast<std::size_t>(i)], b).distance_m;
          const bool coupler = i == static_cast<int>(ArmPart::Coupler);
          const auto obs = static_cast<Obstacle>(o);
          if (!obstacle_in_manifold_frame(obs)) {
            if (i != static_cast<int>(ArmPart::Riser)) flng = std::min(flng, d);
          } else if (obs == Obstacle::ManifoldNoGo) {
            (coupler ? no_go : arm_no_go) = std::min(coupler ? no_go : arm_no_go, d);
          } else if (obs == Obstacle::ManifoldFlange && coupler) {
            flange = std::min(flange, d);
          } else if (obs == Obstacle::ManifoldPipework && coupler) {
            pipework = std::min(pipework, d);
          } else {
            lngc = std::min(lngc, d);
          }
        }
      }
      EXPECT_NEAR(r.flng_m, flng, 1e-9) << k;
      EXPECT_NEAR(r.lngc_m, lngc, 1e-9) << k;
      EXPECT_NEAR(r.arm_no_go_m, arm_no_go, 1e-9) << k;
      EXPECT_NEAR(r.coupler_flange_m, flange, 1e-9) << k;
      EXPECT_NEAR(r.coupler_no_go_m, no_go, 1e-9) << k;
      EXPECT_NEAR(r.coupler_pipework_m, pipework, 1e-9) << k;
      EXPECT_NEAR(r.minimum_m, std::min({flng, lngc, arm_no_go, pipework}), 1e-9) << k;
      EXPECT_NEAR((r.minimum_arm_point_0_m - r.minimum_obstacle_point_0_m).norm(),
                  std::abs(r.minimum_m), 1e-9)
          << k;
      if (r.minimum_m <= 0.0) ++touching;
    }
    // The random poses reach both clear and colliding configurations.
    EXPECT_GT(touching, 0) << name;
    EXPECT_LT(touching, cases) << name;

    const Eigen::Isometry3d X_0m = manifold_at(a.flanging_area.center_m());
    double sink = 0.0;
    test::AllocationScope scope;
    for (int k = 0; k < 50; ++k) {
      kin::JointReadings q = a.parking;
      q.alpha_rad -= 0.01 * k;
      sink += evaluate(model, inst, q, {}, X_0m).minimum_m;
    }
    EXPECT_EQ(scope.count(), 0);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(Clearance, InstallationFromALayout) {
  // The layout of a side-by-side scene, bow to stern: the LNGC's deck edge on its -y side (the
  // one facing the FLNG), the manifold boxes unchanged in R_m.
  sea::SideBySideParameters p;
  p.lngc_heading_rad = 3.14159265358979323846;
  const HullDimensions f = reference_flng_dimensions(), l = reference_lngc_dimensions();
  const InstallationGeometry g =
      installation_geometry(sea::side_by_side_layout(p, f.beam_m, l.beam_m), f, l, 1.0);
  const InstallationGeometry ref = reference_installation(1.0);
  for (Obstacle o : {Obstacle::FlngHull, Obstacle::FlngDeckEdge, Obstacle::FlngPedestal,
                     Obstacle::LngcHull, Obstacle::LngcDeckEdge, Obstacle::ManifoldPipework,
                     Obstacle::ManifoldFlange, Obstacle::ManifoldNoGo}) {
    // In R_m a point on the FLNG side of the LNGC, and one inboard of the manifold.
    for (const Vector3d& x : {Vector3d(3, 2.2, -1.5), Vector3d(0, -1, 0.3), Vector3d(0, 0.2, 0)}) {
      EXPECT_NEAR(point_box_signed_distance(x, g.box(o)), point_box_signed_distance(x, ref.box(o)),
                  1e-9)
          << to_string(o);
    }
  }
  // The reference layout: FLNG side 3 m outboard of the foot, deck 6 m below it (pedestal), LNGC
  // side 2 m outboard of the manifold, its deck 2 m below.
  EXPECT_NEAR(point_box_signed_distance({0, -3.5, -7}, ref.box(Obstacle::FlngHull)), 0.5, 1e-12);
  EXPECT_NEAR(point_box_signed_distance({0, 0, 1}, ref.box(Obstacle::FlngHull)), 7.0, 1e-12);
  EXPECT_NEAR(point_box_signed_distance({0, 0, 1}, ref.box(Obstacle::FlngPedestal)), 1.0, 1e-12);
  EXPECT_NEAR(point_box_signed_distance({0, 2.5, -3}, ref.box(Obstacle::LngcHull)), 0.5, 1e-12);
  EXPECT_NEAR(point_box_signed_distance({0, 1.0, 0}, ref.box(Obstacle::LngcHull)), 2.0, 1e-12);
  EXPECT_NEAR(point_box_signed_distance({0, 1.85, -0.5}, ref.box(Obstacle::LngcDeckEdge)), 0.5,
              1e-12);
  // The 1/4 scale: every length / 4.
  const InstallationGeometry q = reference_installation(0.25);
  for (int o = 0; o < kObstacleCount; ++o) {
    EXPECT_TRUE(q.boxes[static_cast<std::size_t>(o)].half_extents_m.isApprox(
        0.25 * ref.boxes[static_cast<std::size_t>(o)].half_extents_m));
  }
  // Bad layouts are refused, naming what is wrong.
  sea::SceneLayout bad = sea::side_by_side_layout({}, f.beam_m, l.beam_m);
  bad.arm_foot_flng.z() = 10.0;
  EXPECT_THROW((void)installation_geometry(bad, f, l, 1.0), std::invalid_argument);
  bad = sea::side_by_side_layout({}, f.beam_m, l.beam_m);
  bad.manifold_lngc.y() = 30.0;
  EXPECT_THROW((void)installation_geometry(bad, f, l, 1.0), std::invalid_argument);
  HullDimensions nan_hull = l;
  nan_hull.freeboard_m = std::nan("");
  EXPECT_THROW((void)installation_geometry(sea::side_by_side_layout({}, f.beam_m, l.beam_m), f,
                                           nan_hull, 1.0),
               std::invalid_argument);
  EXPECT_THROW((void)reference_installation(0.0), std::invalid_argument);
}

// ----- The arm files' `collision:` section -----

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

void expect_error(const std::string& text, std::initializer_list<std::string> fragments) {
  try {
    (void)kin::parse_loading_arm(text, "arm.yaml");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments) {
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
  }
}

TEST(Clearance, ArmFileCollisionSection) {
  const std::string dcma(kin::builtin_arm_yaml("dcma"));
  const kin::ArmModel a = kin::parse_loading_arm(dcma, "arm.yaml");
  ASSERT_TRUE(a.collision);
  EXPECT_EQ(a.collision->riser_radius_m, 0.6);
  EXPECT_EQ(a.collision->coupler_radius_m, 0.5);
  EXPECT_EQ(arm("olaf").collision->drop_radius_m, 0.075);
  const std::string line = "  drop_radius_m: 0.3 ";
  // The line of drop_radius_m in the file, for the messages.
  int drop_line = 1;
  for (std::size_t i = 0; i < dcma.find(line); ++i) drop_line += dcma[i] == '\n';
  const std::string at = "arm.yaml:" + std::to_string(drop_line) + ": collision.drop_radius_m";
  expect_error(replace(dcma, line, "  drop_radius_m: .nan "), {at, ".nan"});
  expect_error(replace(dcma, line, "  drop_radius_m: -0.3 "), {at, "= -0.3 is out of range"});
  expect_error(replace(dcma, line, "  drop_radius_m: 0 "), {at, "= 0 is out of range"});
  expect_error(replace(dcma, line, "  drop_radius_m: 3e9 "), {at, "3e+09"});
  expect_error(replace(dcma, line, "  drop_radius_m: wide "), {at, "wide"});
  expect_error(replace(dcma, line, "  drop_radius: 0.3 "),
               {"arm.yaml:" + std::to_string(drop_line), "drop_radius", "not a known key"});
  expect_error(replace(dcma, line, "  "), {"arm.yaml:", "collision.drop_radius_m", "missing"});
  // Without the section the arm loads, but has no collision model.
  std::string no_section = dcma.substr(0, dcma.find("collision:")) +
                           dcma.substr(dcma.find("# Inertial data"));
  const kin::ArmModel bare = kin::parse_loading_arm(no_section, "arm.yaml");
  EXPECT_FALSE(bare.collision);
  try {
    const ArmCollisionModel m(bare);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm.yaml: collision: missing"), std::string::npos)
        << e.what();
  }
  // A coupler radius beyond the coupler's reach r6 = 1.2 m.
  const kin::ArmModel fat =
      kin::parse_loading_arm(replace(dcma, "coupler_radius_m: 0.5 ", "coupler_radius_m: 1.5 "),
                             "arm.yaml");
  try {
    const ArmCollisionModel m(fat);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collision.coupler_radius_m: 1.5"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mla::sim
