#include "mla/sim/clearance.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "mla/core/yaml_reader.hpp"
#include "mla/kin/dh.hpp"

namespace mla::sim {

namespace {

using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Below this axis-to-box distance [m] the axis counts as meeting the box (rounding of the
// walk's entry point).
constexpr double kTouchM = 1e-9;

std::string num(double v) { return core::format_number(v); }

// ----- Full-scale fittings (docs/sim.md, "Clearance geometry"); multiplied by the scale -----
// Bulwark / guard rail along a deck edge: 1.0 m high (the minimum guard-rail height of the Load
// Line Convention, Reg. 25), 0.3 m wide (chosen).
constexpr double kDeckEdgeHeightM = 1.0;
constexpr double kDeckEdgeWidthM = 0.3;
// Pedestal under the arm foot, when the foot stands above the deck: 2 m square (chosen: about
// twice the riser's diameter).
constexpr double kPedestalHalfWidthM = 1.0;
// Presentation flange: 16 in class 300 (chosen, matching the 16 in arms; outside diameter
// 648 mm by ASME B16.5), enveloped by a square box; 0.1 m deep along y_m (the flange and the end
// of its spool, chosen).
constexpr double kFlangeHalfSizeM = 0.324;
constexpr double kFlangeDepthM = 0.1;
// Manifold pipework behind the flange: pipe, emergency shut-down valve, strainer and supports,
// enveloped by a box 0.8 m wide, from the flange's back 2.5 m inboard, from the LNGC deck up to
// 0.4 m above the flange centre (chosen).
constexpr double kPipeworkHalfWidthM = 0.4;
constexpr double kPipeworkLengthM = 2.5;
constexpr double kPipeworkTopM = 0.4;
// No-go volume in front of the flange face: 1.0 m square (the flange's radius plus 0.18 m,
// chosen), 0.5 m deep along y_m (chosen: half the DCMA's pursuit distance d_p = 1 m, and less
// than the 0.9 m between the coupler face and the drop pipe's surface, r6 - drop radius, so that
// at flanging only the coupler lies inside).
constexpr double kNoGoHalfSizeM = 0.5;
constexpr double kNoGoDepthM = 0.5;

// Freeboards of the reference vessels (docs/sea.md, "The reference layout").
constexpr double kFlngFreeboardM = 16.0;
constexpr double kLngcFreeboardM = 14.0;

Vector3d clamp_to_box(const Vector3d& q, const Vector3d& h) noexcept {
  return q.cwiseMax(-h).cwiseMin(h);
}

// Closest point of the segment p0 + t d (t in [0, 1]) to the axis-aligned box [-h, h]: the
// squared distance along the segment is convex and piecewise quadratic, with breakpoints where
// a coordinate crosses a face plane; walk the pieces left to right and stop at the first whose
// end has a non-negative slope: the minimizer lies in it (exact up to rounding).
inline double segment_aabb_t(const Vector3d& p0, const Vector3d& d, const Vector3d& h) noexcept {
  // Half the slope at t: d . (p(t) - clamp(p(t))). Non-negative at 0: the start is the nearest;
  // non-positive at 1: the end is (most pairs of an arm and its surroundings end here).
  const auto slope = [&](double t) {
    const Vector3d p = p0 + t * d;
    return d.dot(p - clamp_to_box(p, h));
  };
  if (slope(0.0) >= 0.0) return 0.0;
  if (slope(1.0) <= 0.0) return 1.0;
  double bp[7];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    const double inv = 1.0 / d[i];
    const double t1 = (-h[i] - p0[i]) * inv, t2 = (h[i] - p0[i]) * inv;
    if (t1 > 0.0 && t1 < 1.0) bp[n++] = t1;
    if (t2 > 0.0 && t2 < 1.0) bp[n++] = t2;
  }
  for (int i = 1; i < n; ++i) {  // insertion sort of at most 6 values
    const double v = bp[i];
    int j = i - 1;
    while (j >= 0 && bp[j] > v) {
      bp[j + 1] = bp[j];
      --j;
    }
    bp[j + 1] = v;
  }
  bp[n] = 1.0;
  double ta = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double tb = bp[k];
    const double tm = 0.5 * (ta + tb);
    // Half the slope of the squared distance on this piece: a t + b.
    double a = 0.0, b = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double p = p0[i] + tm * d[i];
      if (p > h[i]) {
        a += d[i] * d[i];
        b += d[i] * (p0[i] - h[i]);
      } else if (p < -h[i]) {
        a += d[i] * d[i];
        b += d[i] * (p0[i] + h[i]);
      }
    }
    if (a * tb + b >= 0.0) return a > 0.0 ? std::clamp(-b / a, ta, tb) : ta;
    ta = tb;
  }
  return 1.0;
}

// The deepest point of the segment p0 + t d inside the box [-h, h] (the segment meets the box):
// max over t of min_i (h_i - |p_i(t)|), a concave piecewise-linear function whose maximum lies
// at an end or where two of its six lines cross. Returns t; `depth` receives the value.
double deepest_in_aabb(const Vector3d& p0, const Vector3d& d, const Vector3d& h,
                       double& depth) noexcept {
  // Lines l_k(t) = c_k + s_k t, k = 2 i + (0: h_i - p_i, 1: h_i + p_i).
  double c[6], s[6];
  for (int i = 0; i < 3; ++i) {
    c[2 * i] = h[i] - p0[i];
    s[2 * i] = -d[i];
    c[2 * i + 1] = h[i] + p0[i];
    s[2 * i + 1] = d[i];
  }
  const auto phi = [&](double t) {
    double m = kInf;
    for (int k = 0; k < 6; ++k) m = std::min(m, c[k] + s[k] * t);
    return m;
  };
  double best_t = 0.0, best = phi(0.0);
  const auto consider = [&](double t) {
    const double v = phi(t);
    if (v > best) {
      best = v;
      best_t = t;
    }
  };
  consider(1.0);
  for (int k = 0; k < 6; ++k) {
    for (int l = k + 1; l < 6; ++l) {
      const double ds = s[k] - s[l];
      if (ds == 0.0) continue;
      const double t = (c[l] - c[k]) / ds;
      if (t > 0.0 && t < 1.0) consider(t);
    }
  }
  depth = best;
  return best_t;
}

// Nearest face point of a point q inside the box [-h, h], and the outward normal of that face.
Vector3d exit_point(const Vector3d& q, const Vector3d& h, Vector3d& normal) noexcept {
  int axis = 0;
  double best = kInf;
  for (int i = 0; i < 3; ++i) {
    const double m = h[i] - std::abs(q[i]);
    if (m < best) {
      best = m;
      axis = i;
    }
  }
  Vector3d out = q;
  const double sign = q[axis] < 0.0 ? -1.0 : 1.0;
  out[axis] = sign * h[axis];
  normal = Vector3d::Zero();
  normal[axis] = sign;
  return out;
}

void check_finite_vector(const Vector3d& v, const std::string& what) {
  if (!v.allFinite()) throw std::invalid_argument(what + " must be finite");
}

// A box given in a parent frame's axes, moved into a child frame: centre c_p, axes aligned with
// the parent's; R_cp maps parent vectors to the child, p_pc is the child origin in the parent.
OrientedBox box_in(const Eigen::Matrix3d& R_cp, const Vector3d& p_pc, const Vector3d& c_p,
                   const Vector3d& half) {
  OrientedBox b;
  b.center_m = R_cp * (c_p - p_pc);
  b.rotation = R_cp;
  b.half_extents_m = half;
  return b;
}

// capsule_box's distance alone (no witness points), the capsule's axis p0 + t d already in the
// box frame: what the group minima need.
inline double capsule_aabb_distance(const Vector3d& p0, const Vector3d& d, double radius_m,
                                    const Vector3d& h) noexcept {
  const Vector3d q = p0 + segment_aabb_t(p0, d, h) * d;
  const double dist = (q - clamp_to_box(q, h)).norm();
  if (dist > kTouchM) return dist - radius_m;
  double depth = 0.0;
  (void)deepest_in_aabb(p0, d, h, depth);
  return -(radius_m + std::max(depth, 0.0));
}

inline double capsule_box_distance(const Capsule& capsule, const OrientedBox& box) noexcept {
  const Eigen::Matrix3d& R = box.rotation;
  const Vector3d p0 = R.transpose() * (capsule.a_m - box.center_m);
  const Vector3d d = R.transpose() * (capsule.b_m - capsule.a_m);
  return capsule_aabb_distance(p0, d, capsule.radius_m, box.half_extents_m);
}

}  // namespace

// ----- Primitives -----

Proximity segment_segment(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                          const Vector3d& q1) noexcept {
  // Ericson, Real-Time Collision Detection, Sec. 5.1.9, with relative thresholds for the
  // degenerate and parallel cases.
  const Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-300;
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    // both points
  } else if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      // Parallel (denom ~ 0 relative to a e): any s gives the distance; take 0 and let the
      // clamping below find the pair.
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  Proximity out;
  out.point_a_m = p0 + s * d1;
  out.point_b_m = q0 + t * d2;
  out.distance_m = (out.point_a_m - out.point_b_m).norm();
  return out;
}

Proximity capsule_capsule(const Capsule& a, const Capsule& b) noexcept {
  Proximity p = segment_segment(a.a_m, a.b_m, b.a_m, b.b_m);
  const double d = p.distance_m;
  if (d > 0.0) {
    const Vector3d n = (p.point_b_m - p.point_a_m) / d;
    p.point_a_m += a.radius_m * n;
    p.point_b_m -= b.radius_m * n;
  } else {
    p.point_b_m = p.point_a_m;
  }
  p.distance_m = d - a.radius_m - b.radius_m;
  return p;
}

Proximity capsule_box(const Capsule& capsule, const OrientedBox& box) noexcept {
  const Eigen::Matrix3d& R = box.rotation;
  const Vector3d& h = box.half_extents_m;
  const Vector3d p0 = R.transpose() * (capsule.a_m - box.center_m);
  const Vector3d d = R.transpose() * (capsule.b_m - capsule.a_m);
  const double t = segment_aabb_t(p0, d, h);
  Vector3d q = p0 + t * d;
  Vector3d on_box = clamp_to_box(q, h);
  const double dist = (q - on_box).norm();
  Proximity out;
  Vector3d on_capsule;
  // The walk stops at the first point of least distance: where the axis enters the box, up to
  // rounding. Within a nanometre of the box the axis counts as touching it, so that an axis
  // running through the box is measured by its deepest point.
  if (dist > kTouchM) {
    // Towards the box: the capsule's surface point (inside the box when they overlap).
    on_capsule = q + (capsule.radius_m / dist) * (on_box - q);
    out.distance_m = dist - capsule.radius_m;
  } else {
    // The axis inside: its deepest point, the nearest face beyond it, and the capsule's surface
    // point opposite that face.
    double depth = 0.0;
    q = p0 + deepest_in_aabb(p0, d, h, depth) * d;
    Vector3d n;
    on_box = exit_point(q, h, n);
    on_capsule = q - capsule.radius_m * n;
    out.distance_m = -(capsule.radius_m + std::max(depth, 0.0));
  }
  out.point_a_m = box.center_m + R * on_capsule;
  out.point_b_m = box.center_m + R * on_box;
  return out;
}

double point_box_signed_distance(const Vector3d& p_m, const OrientedBox& box,
                                 Vector3d* closest_m) noexcept {
  const Vector3d q = box.rotation.transpose() * (p_m - box.center_m);
  const Vector3d& h = box.half_extents_m;
  const Vector3d c = clamp_to_box(q, h);
  const double outside = (q - c).norm();
  if (outside > 0.0) {
    if (closest_m != nullptr) *closest_m = box.center_m + box.rotation * c;
    return outside;
  }
  Vector3d n;
  const Vector3d e = exit_point(q, h, n);
  if (closest_m != nullptr) *closest_m = box.center_m + box.rotation * e;
  return -(e - q).norm();
}

// ----- The arm -----

const char* to_string(ArmPart part) noexcept {
  switch (part) {
    case ArmPart::Riser: return "riser";
    case ArmPart::Turntable: return "turntable";
    case ArmPart::Inboard: return "inboard arm";
    case ArmPart::Outboard: return "outboard arm";
    case ArmPart::Drop: return "Style 80 and drop pipe";
    case ArmPart::Coupler: return "coupler";
  }
  return "?";
}

ArmCollisionModel::ArmCollisionModel(const kin::ArmModel& arm) : arm_(arm) {
  if (!arm.collision) {
    throw std::invalid_argument(arm.source +
                                ": collision: missing (the clearance geometry needs the capsule "
                                "radii of the arm, docs/kin.md)");
  }
  const kin::ArmCollision& c = *arm.collision;
  radius_m_ = {c.riser_radius_m, c.riser_radius_m,  c.inboard_radius_m,
               c.outboard_radius_m, c.drop_radius_m, c.coupler_radius_m};
  for (double r : radius_m_) {
    if (!(std::isfinite(r) && r > 0.0)) {
      throw std::invalid_argument(arm.source + ": collision: every radius must be finite and > 0");
    }
  }
  if (!(c.coupler_radius_m < std::abs(arm.geometry.r6_m))) {
    throw std::invalid_argument(
        arm.source + ": collision.coupler_radius_m: " + num(c.coupler_radius_m) +
        " m is not smaller than the coupler's reach geometry.r6_m = " +
        num(arm.geometry.r6_m) + " m (its cap would stick out behind the swivel)");
  }
}

std::array<Capsule, kArmPartCount> ArmCollisionModel::capsules(
    const kin::JointReadings& true_angles, const kin::FlngAttitude& attitude) const noexcept {
  // The points of kin::arm_points, plus the coupler axis y_c from the same frames.
  const kin::ArmDhVector q = kin::dh_from_readings(true_angles, attitude);
  const kin::DhFrames f = kin::dh_frames(arm_.chain, kin::DhVector(q));
  const Vector3d p1 = f.X_0j[1].translation(), p2 = f.X_0j[2].translation(),
                 p3 = f.X_0j[3].translation(), p4 = f.X_0j[4].translation(),
                 p5 = f.X_0j[5].translation(), p6 = f.X_0tool.translation();
  const double rc = radius_m_[static_cast<std::size_t>(ArmPart::Coupler)];
  const Vector3d coupler_front = p6 + rc * f.X_0tool.linear().col(1);
  std::array<Capsule, kArmPartCount> c;
  const Vector3d ends[kArmPartCount][2] = {{Vector3d::Zero(), p1}, {p1, p2}, {p2, p3},
                                           {p3, p4},               {p4, p5}, {p5, coupler_front}};
  for (int i = 0; i < kArmPartCount; ++i) {
    c[static_cast<std::size_t>(i)] = {ends[i][0], ends[i][1],
                                      radius_m_[static_cast<std::size_t>(i)]};
  }
  return c;
}

// ----- The installation -----

const char* to_string(Obstacle obstacle) noexcept {
  switch (obstacle) {
    case Obstacle::FlngHull: return "FLNG hull";
    case Obstacle::FlngDeckEdge: return "FLNG deck edge";
    case Obstacle::FlngPedestal: return "arm pedestal";
    case Obstacle::LngcHull: return "LNGC hull";
    case Obstacle::LngcDeckEdge: return "LNGC deck edge";
    case Obstacle::ManifoldPipework: return "manifold pipework";
    case Obstacle::ManifoldFlange: return "manifold flange";
    case Obstacle::ManifoldNoGo: return "manifold no-go volume";
  }
  return "?";
}

void InstallationGeometry::validate() const {
  for (int i = 0; i < kObstacleCount; ++i) {
    const auto o = static_cast<Obstacle>(i);
    const std::string name = std::string("installation: ") + to_string(o);
    if (!present[static_cast<std::size_t>(i)]) {
      if (o == Obstacle::FlngHull || o == Obstacle::LngcHull || o == Obstacle::ManifoldFlange ||
          o == Obstacle::ManifoldNoGo) {
        throw std::invalid_argument(name + " is missing");
      }
      continue;
    }
    const OrientedBox& b = box(o);
    check_finite_vector(b.center_m, name + ": centre");
    check_finite_vector(b.half_extents_m, name + ": half extents");
    if (!(b.half_extents_m.minCoeff() >= 0.0)) {
      throw std::invalid_argument(name + ": half extents must be >= 0");
    }
    if (!b.rotation.allFinite() ||
        !(b.rotation.transpose() * b.rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
        !(b.rotation.determinant() > 0.0)) {
      throw std::invalid_argument(name + ": rotation is not a proper orthonormal matrix");
    }
  }
}

void HullDimensions::validate(const char* name) const {
  const auto check = [&](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string(name) + "." + field + " = " + num(v) +
                                  " must be finite and > 0");
    }
  };
  check(length_m, "length_m");
  check(beam_m, "beam_m");
  check(freeboard_m, "freeboard_m");
  check(draft_m, "draft_m");
}

HullDimensions reference_flng_dimensions() {
  const sea::ParametricHull h = sea::reference_flng_hull();
  return {h.length_m, h.beam_m, kFlngFreeboardM, h.draft_m};
}

HullDimensions reference_lngc_dimensions() {
  const sea::ParametricHull h = sea::reference_lngc_hull();
  return {h.length_m, h.beam_m, kLngcFreeboardM, h.draft_m};
}

InstallationGeometry installation_geometry(const sea::SceneLayout& layout,
                                           const HullDimensions& flng, const HullDimensions& lngc,
                                           double scale) {
  layout.validate();
  flng.validate("flng");
  lngc.validate("lngc");
  if (!(std::isfinite(scale) && scale > 0.0)) {
    throw std::invalid_argument("installation_geometry: scale = " + num(scale) +
                                " must be finite and > 0");
  }
  const Vector3d& foot = layout.arm_foot_flng;
  const Vector3d& man = layout.manifold_lngc;
  if (!(std::abs(foot.y()) <= 0.5 * flng.beam_m && std::abs(foot.x()) <= 0.5 * flng.length_m)) {
    throw std::invalid_argument("installation_geometry: the arm foot (" + num(foot.x()) +
                                ", " + num(foot.y()) +
                                ") m lies outside the FLNG's deck");
  }
  if (!(foot.z() >= flng.freeboard_m)) {
    throw std::invalid_argument("installation_geometry: the arm foot " + num(foot.z()) +
                                " m above the waterline lies below the FLNG deck (freeboard " +
                                num(flng.freeboard_m) + " m)");
  }
  if (!(std::abs(man.y()) <= 0.5 * lngc.beam_m && std::abs(man.x()) <= 0.5 * lngc.length_m)) {
    throw std::invalid_argument("installation_geometry: the manifold (" + num(man.x()) +
                                ", " + num(man.y()) +
                                ") m lies outside the LNGC's deck");
  }
  const double pipework_top = kPipeworkTopM * scale;
  if (!(man.z() > lngc.freeboard_m)) {
    throw std::invalid_argument("installation_geometry: the manifold " + num(man.z()) +
                                " m above the waterline is not above the LNGC deck (freeboard " +
                                num(lngc.freeboard_m) + " m)");
  }
  InstallationGeometry g;
  const auto set = [&](Obstacle o, const OrientedBox& b) {
    g.boxes[static_cast<std::size_t>(o)] = b;
    g.present[static_cast<std::size_t>(o)] = true;
  };
  const double edge_w = kDeckEdgeWidthM * scale, edge_h = kDeckEdgeHeightM * scale;

  // FLNG, built in its body axes (parallel to R_0), moved to R_0 (origin the arm foot).
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double sf = foot.y() < 0.0 ? -1.0 : 1.0;  // the side nearest the arm foot
  set(Obstacle::FlngHull,
      box_in(I, foot, {0.0, 0.0, 0.5 * (flng.freeboard_m - flng.draft_m)},
             {0.5 * flng.length_m, 0.5 * flng.beam_m, 0.5 * (flng.freeboard_m + flng.draft_m)}));
  set(Obstacle::FlngDeckEdge,
      box_in(I, foot, {0.0, sf * (0.5 * flng.beam_m - 0.5 * edge_w), flng.freeboard_m + 0.5 * edge_h},
             {0.5 * flng.length_m, 0.5 * edge_w, 0.5 * edge_h}));
  const double pedestal_h = foot.z() - flng.freeboard_m;
  if (pedestal_h > 1e-9 * scale) {
    const double w = kPedestalHalfWidthM * scale;
    set(Obstacle::FlngPedestal,
        box_in(I, foot, {foot.x(), foot.y(), flng.freeboard_m + 0.5 * pedestal_h},
               {w, w, 0.5 * pedestal_h}));
  }

  // LNGC, built in its body axes, moved to R_m: R_m is parallel to R_r at rest and the LNGC's
  // body axes are Rz(heading) in R_r, so v_m = Rz(heading) v_lngc.
  const Eigen::Matrix3d R_ml =
      Eigen::AngleAxisd(layout.lngc_heading_rad, Vector3d::UnitZ()).toRotationMatrix();
  const double sl = (R_ml.transpose() * Vector3d::UnitY()).y() < 0.0 ? -1.0 : 1.0;
  set(Obstacle::LngcHull,
      box_in(R_ml, man, {0.0, 0.0, 0.5 * (lngc.freeboard_m - lngc.draft_m)},
             {0.5 * lngc.length_m, 0.5 * lngc.beam_m, 0.5 * (lngc.freeboard_m + lngc.draft_m)}));
  set(Obstacle::LngcDeckEdge,
      box_in(R_ml, man,
             {0.0, sl * (0.5 * lngc.beam_m - 0.5 * edge_w), lngc.freeboard_m + 0.5 * edge_h},
             {0.5 * lngc.length_m, 0.5 * edge_w, 0.5 * edge_h}));

  // The manifold, directly in R_m (face centre at the origin, y_m towards the FLNG).
  const double fd = kFlangeDepthM * scale, fh = kFlangeHalfSizeM * scale;
  set(Obstacle::ManifoldFlange, box_in(I, Vector3d::Zero(), {0.0, -0.5 * fd, 0.0}, {fh, 0.5 * fd, fh}));
  const double deck_m = lngc.freeboard_m - man.z();  // the LNGC deck in R_m (< 0)
  const double pl = kPipeworkLengthM * scale, pw = kPipeworkHalfWidthM * scale;
  set(Obstacle::ManifoldPipework,
      box_in(I, Vector3d::Zero(), {0.0, -fd - 0.5 * pl, 0.5 * (deck_m + pipework_top)},
             {pw, 0.5 * pl, 0.5 * (pipework_top - deck_m)}));
  const double nd = kNoGoDepthM * scale, nh = kNoGoHalfSizeM * scale;
  set(Obstacle::ManifoldNoGo, box_in(I, Vector3d::Zero(), {0.0, 0.5 * nd, 0.0}, {nh, 0.5 * nd, nh}));
  g.validate();
  return g;
}

InstallationGeometry reference_installation(double scale) {
  if (!(std::isfinite(scale) && scale > 0.0)) {
    throw std::invalid_argument("reference_installation: scale = " + num(scale) +
                                " must be finite and > 0");
  }
  HullDimensions flng = reference_flng_dimensions(), lngc = reference_lngc_dimensions();
  sea::SceneLayout layout =
      sea::side_by_side_layout(sea::SideBySideParameters{}, flng.beam_m, lngc.beam_m);
  layout.lngc_origin_r *= scale;
  layout.arm_foot_flng *= scale;
  layout.manifold_lngc *= scale;
  for (HullDimensions* h : {&flng, &lngc}) {
    h->length_m *= scale;
    h->beam_m *= scale;
    h->freeboard_m *= scale;
    h->draft_m *= scale;
  }
  return installation_geometry(layout, flng, lngc, scale);
}

// ----- Evaluation -----

namespace {

// The running minimum of one group of pairs.
struct Best {
  double distance_m = kInf;
  ArmPart part = ArmPart::Riser;
  Obstacle obstacle = Obstacle::FlngHull;
  Vector3d arm_point = Vector3d::Zero();
  Vector3d obstacle_point = Vector3d::Zero();
  bool in_manifold_frame = false;
};

// One arm-obstacle pair of a group, the capsule's axis in the box frame (p0 + t d), and a lower
// bound of its signed distance: the gap between the axis' bounding box and the box, per axis,
// minus the radius (each coordinate of a point of the axis lies at least that far from the
// box's); when the bounding boxes overlap, -(radius + the box's least half extent), the deepest
// an axis can be inside.
struct Pair {
  double bound_m;
  double radius_m;
  Vector3d p0, d;
  std::int8_t part;
  std::int8_t obstacle;
};
constexpr int kMaxGroupPairs = kArmPartCount * 4;

// The pair of the capsule between the arm points a and b (in the box frame) and the box.
inline Pair make_pair(const Vector3d& a, const Vector3d& b, double radius_m, const Vector3d& h,
                      int part, Obstacle o) noexcept {
  Pair pr;
  pr.p0 = a;
  pr.d = b - a;
  const Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const Vector3d gap = (lo - h).cwiseMax(-h - hi).cwiseMax(0.0);
  const double g2 = gap.squaredNorm();
  pr.bound_m = g2 > 0.0 ? std::sqrt(g2) - radius_m : -(radius_m + h.minCoeff());
  pr.radius_m = radius_m;
  pr.part = static_cast<std::int8_t>(part);
  pr.obstacle = static_cast<std::int8_t>(o);
  return pr;
}

// The group's minimum by branch and bound: the pair of least bound computed exactly first (it
// is most often the minimum), then every other pair whose bound can beat the minimum so far.
void minimize(const Pair* pairs, int n, const InstallationGeometry& installation,
              Best& best) noexcept {
  if (n == 0) return;
  int first = 0;
  for (int k = 1; k < n; ++k) {
    if (pairs[k].bound_m < pairs[first].bound_m) first = k;
  }
  const auto exact = [&](const Pair& pr) {
    const double d = capsule_aabb_distance(
        pr.p0, pr.d, pr.radius_m,
        installation.boxes[static_cast<std::size_t>(pr.obstacle)].half_extents_m);
    if (d < best.distance_m) {
      const auto o = static_cast<Obstacle>(pr.obstacle);
      best.distance_m = d;
      best.part = static_cast<ArmPart>(pr.part);
      best.obstacle = o;
      best.in_manifold_frame = obstacle_in_manifold_frame(o);
    }
  };
  exact(pairs[first]);
  for (int k = 0; k < n; ++k) {
    if (k != first && pairs[k].bound_m < best.distance_m) exact(pairs[k]);
  }
}

// The witness points of the group's minimum (same computation as its distance).
void witness(const std::array<Capsule, kArmPartCount>& caps_0,
             const std::array<Capsule, kArmPartCount>& caps_m,
             const InstallationGeometry& installation, Best& best) noexcept {
  if (!(best.distance_m < kInf)) return;
  const std::size_t i = static_cast<std::size_t>(best.part);
  const Proximity p = capsule_box(best.in_manifold_frame ? caps_m[i] : caps_0[i],
                                  installation.box(best.obstacle));
  best.arm_point = p.point_a_m;
  best.obstacle_point = p.point_b_m;
}

}  // namespace

ClearanceReport evaluate(const ArmCollisionModel& arm, const InstallationGeometry& installation,
                         const kin::JointReadings& true_angles, const kin::FlngAttitude& attitude,
                         const Eigen::Isometry3d& X_0m) noexcept {
  const std::array<Capsule, kArmPartCount> caps_0 = arm.capsules(true_angles, attitude);
  // The arm in R_m too, so that the manifold's boxes need no transformation.
  const Eigen::Matrix3d R_m0 = X_0m.linear().transpose();
  const Vector3d& p_0m = X_0m.translation();
  std::array<Capsule, kArmPartCount> caps_m;
  for (std::size_t i = 0; i < caps_0.size(); ++i) {
    const Capsule& c = caps_0[i];
    caps_m[i] = {R_m0 * (c.a_m - p_0m), R_m0 * (c.b_m - p_0m), c.radius_m};
  }
  // The capsules' ends are the arm's points: capsule i runs from point i to point i + 1.
  constexpr int kPoints = kArmPartCount + 1;
  std::array<Vector3d, kPoints> points_0;
  for (int i = 0; i < kArmPartCount; ++i) points_0[static_cast<std::size_t>(i)] = caps_0[static_cast<std::size_t>(i)].a_m;
  points_0[kArmPartCount] = caps_0[kArmPartCount - 1].b_m;
  Pair flng_pairs[kMaxGroupPairs], lngc_pairs[kMaxGroupPairs], no_go_pairs[kMaxGroupPairs];
  Pair coupler_pipework_pair[1];
  int n_flng = 0, n_lngc = 0, n_no_go = 0, n_coupler_pipework = 0;
  constexpr int kCoupler = static_cast<int>(ArmPart::Coupler);
  constexpr int kRiser = static_cast<int>(ArmPart::Riser);
  // Every part in [first, last) against the box: the arm's points moved once into its frame.
  const auto add = [&](Pair* pairs, int& n, Obstacle o, int first, int last) {
    const std::size_t k = static_cast<std::size_t>(o);
    if (!installation.present[k]) return;
    const OrientedBox& b = installation.boxes[k];
    // R_0 -> box frame: R_b^T (R_m0 (x - p_0m) - c_b) for the boxes in R_m.
    Eigen::Matrix3d R_b0 = b.rotation.transpose();
    Vector3d o_b = -(R_b0 * b.center_m);
    if (obstacle_in_manifold_frame(o)) {
      o_b -= R_b0 * (R_m0 * p_0m);
      R_b0 = R_b0 * R_m0;
    }
    Vector3d local[kPoints];
    for (int i = first; i <= last; ++i) local[i] = R_b0 * points_0[static_cast<std::size_t>(i)] + o_b;
    for (int i = first; i < last; ++i) {
      pairs[n++] = make_pair(local[i], local[i + 1], arm.radius_m(static_cast<ArmPart>(i)),
                             b.half_extents_m, i, o);
    }
  };
  for (Obstacle o : {Obstacle::FlngHull, Obstacle::FlngDeckEdge, Obstacle::FlngPedestal}) {
    add(flng_pairs, n_flng, o, kRiser + 1, kArmPartCount);
  }
  for (Obstacle o : {Obstacle::LngcHull, Obstacle::LngcDeckEdge}) {
    add(lngc_pairs, n_lngc, o, kRiser, kArmPartCount);
  }
  add(lngc_pairs, n_lngc, Obstacle::ManifoldPipework, kRiser, kCoupler);
  add(lngc_pairs, n_lngc, Obstacle::ManifoldFlange, kRiser, kCoupler);
  // The coupler to the pipework apart: at flanging it is within the flange's depth of it by
  // design (clearance_of_phase, monitored_clearance).
  add(coupler_pipework_pair, n_coupler_pipework, Obstacle::ManifoldPipework, kCoupler, kArmPartCount);
  add(no_go_pairs, n_no_go, Obstacle::ManifoldNoGo, kRiser, kCoupler);
  Best flng, lngc, arm_no_go, coupler_pipework;
  minimize(flng_pairs, n_flng, installation, flng);
  minimize(lngc_pairs, n_lngc, installation, lngc);
  minimize(no_go_pairs, n_no_go, installation, arm_no_go);
  minimize(coupler_pipework_pair, n_coupler_pipework, installation, coupler_pipework);
  const Capsule& coupler = caps_m[static_cast<std::size_t>(kCoupler)];
  const double coupler_flange =
      capsule_box_distance(coupler, installation.box(Obstacle::ManifoldFlange));
  const double coupler_no_go =
      capsule_box_distance(coupler, installation.box(Obstacle::ManifoldNoGo));

  ClearanceReport r;
  r.flng_m = flng.distance_m;
  r.lngc_m = lngc.distance_m;
  r.coupler_pipework_m = coupler_pipework.distance_m;
  r.arm_no_go_m = arm_no_go.distance_m;
  r.coupler_flange_m = coupler_flange;
  r.coupler_no_go_m = coupler_no_go;
  r.coupler_in_no_go = coupler_no_go <= 0.0;
  Best* m = &flng;
  if (lngc.distance_m < m->distance_m) m = &lngc;
  if (arm_no_go.distance_m < m->distance_m) m = &arm_no_go;
  if (coupler_pipework.distance_m < m->distance_m) m = &coupler_pipework;
  witness(caps_0, caps_m, installation, *m);
  r.minimum_m = m->distance_m;
  r.minimum_part = m->part;
  r.minimum_obstacle = m->obstacle;
  r.minimum_arm_point_0_m = m->in_manifold_frame ? Vector3d(X_0m * m->arm_point) : m->arm_point;
  r.minimum_obstacle_point_0_m =
      m->in_manifold_frame ? Vector3d(X_0m * m->obstacle_point) : m->obstacle_point;
  return r;
}

bool connecting_phase(connect::Phase phase) noexcept {
  using connect::Phase;
  return phase == Phase::Approach || phase == Phase::Flanging || phase == Phase::Clamped ||
         phase == Phase::Disconnecting;
}

double clearance_of_phase(const ClearanceReport& r, connect::Phase phase, bool leaving_no_go,
                          const char** what) noexcept {
  *what = nullptr;
  double c = r.minimum_m;
  if (!connecting_phase(phase)) {
    if (r.coupler_flange_m < c) c = r.coupler_flange_m, *what = "manifold_flange";
    if (!leaving_no_go && r.coupler_no_go_m < c) c = r.coupler_no_go_m, *what = "manifold_no_go";
  }
  return c;
}

double monitored_clearance(const ClearanceReport& r, connect::Phase phase,
                           bool leaving_no_go) noexcept {
  const char* what = nullptr;
  if (!connecting_phase(phase)) return clearance_of_phase(r, phase, leaving_no_go, &what);
  return std::min({r.flng_m, r.lngc_m, r.arm_no_go_m});
}

}  // namespace mla::sim
