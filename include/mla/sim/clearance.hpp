// Collision geometry and minimum clearance between a loading arm and its surroundings: exact
// distances between capsules, segments, points and oriented boxes; the arm's collision model
// (capsules along its links, radii from the arm file's `collision:` section); the installation's
// obstacles (FLNG hull, deck edge and pedestal fixed in R_0; LNGC hull, deck edge, manifold
// pipework, presentation flange and the manifold's no-go volume fixed in R_m); and `evaluate`,
// which gives the clearances of one arm pose for the closed loop (docs/sim.md, "Clearance
// geometry").
//
// Units SI (m, rad). Frames (docs/notation.md): R_0 the arm foot on the FLNG deck, R_m the LNGC
// manifold (y_m pointing from the manifold face towards the FLNG, z_m up; R_c = R_m at flanging).
//
// Signed distances: > 0 the exact separation of the two solids; <= 0 they touch or overlap. For
// a capsule whose axis stays outside the other solid the negative value is the exact penetration
// depth (radius - axis distance); once the axis itself enters, the value is -(radius + depth of
// the axis' deepest point inside), a lower bound of the depth's magnitude that keeps growing
// with the overlap.
//
// Real-time contract: every distance function and `evaluate` allocate nothing, throw nothing and
// take well under 2 us (bench/sim_bench.cpp, BM_Clearance). Inputs must be finite (the callers
// validate at the edge); the builders validate and throw.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "mla/connect/procedure.hpp"
#include "mla/kin/loading_arm.hpp"
#include "mla/sea/scene.hpp"

namespace mla::sim {

// ----- Primitives (all in one common frame, metres) -----

// A capsule: the points within radius_m of the segment [a_m, b_m] (a_m == b_m: a sphere).
struct Capsule {
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;  // >= 0 (0: the bare segment)
};

// An oriented box: centre, rotation (columns: the box axes in the common frame, orthonormal) and
// half extents along those axes (>= 0; 0 on an axis: a flat box).
struct OrientedBox {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
};

// A signed distance [m] and its two witness points [m] (on the first and the second solid's
// surface when separated; when the solids overlap, the first point is the deepest point of the
// first one's axis pushed by its radius, the second the nearest surface point of the second).
struct Proximity {
  double distance_m = 0.0;
  Eigen::Vector3d point_a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_b_m = Eigen::Vector3d::Zero();
};

// Distance [m] >= 0 between the segments [p0, p1] and [q0, q1], exact for parallel, crossing and
// degenerate (point) segments; the witness points lie on the segments.
[[nodiscard]] Proximity segment_segment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                        const Eigen::Vector3d& q0,
                                        const Eigen::Vector3d& q1) noexcept;
// Signed distance [m] between two capsules: axis distance - both radii (witnesses on the
// surfaces); when the axes meet, -(radius_a + radius_b) at the meeting point.
[[nodiscard]] Proximity capsule_capsule(const Capsule& a, const Capsule& b) noexcept;
// Signed distance [m] from a capsule to an oriented box (header comment: the sign convention);
// point_a_m on the capsule, point_b_m on the box surface.
[[nodiscard]] Proximity capsule_box(const Capsule& capsule, const OrientedBox& box) noexcept;
// Signed distance [m] from a point to an oriented box: > 0 outside (Euclidean distance to the
// box), < 0 inside (minus the distance to the nearest face), 0 on the surface. `closest_m`
// (optional) receives the nearest point of the box surface.
[[nodiscard]] double point_box_signed_distance(const Eigen::Vector3d& p_m, const OrientedBox& box,
                                               Eigen::Vector3d* closest_m = nullptr) noexcept;

// ----- The arm -----

// The capsules of the arm, each between two of kin::arm_points: riser (deck foot to riser top,
// bolted to the deck), turntable (riser top to inboard joint, riser radius), inboard (inboard to
// outboard joint), outboard (outboard to Style 80 joint), drop (Style 80 joint to swivel origin:
// the Style 80 and its drop pipe), coupler (swivel origin to the coupler face, its front cap
// tangent to the face plane at the face centre).
enum class ArmPart : int { Riser = 0, Turntable, Inboard, Outboard, Drop, Coupler };
inline constexpr int kArmPartCount = 6;
[[nodiscard]] const char* to_string(ArmPart part) noexcept;

class ArmCollisionModel {
 public:
  // Throws std::invalid_argument naming the arm's source when it has no `collision:` section or
  // when the coupler radius is not smaller than the coupler's reach r6 (its cap would stick out
  // behind the swivel axis).
  explicit ArmCollisionModel(const kin::ArmModel& arm);

  [[nodiscard]] const kin::ArmModel& arm() const noexcept { return arm_; }
  [[nodiscard]] double radius_m(ArmPart part) const noexcept {
    return radius_m_[static_cast<std::size_t>(part)];
  }
  // The capsules in R_0 [m] for the true joint readings and the FLNG attitude (the Style 80
  // hangs along the earth vertical), indexed by ArmPart.
  [[nodiscard]] std::array<Capsule, kArmPartCount> capsules(
      const kin::JointReadings& true_angles, const kin::FlngAttitude& attitude) const noexcept;

 private:
  kin::ArmModel arm_;
  std::array<double, kArmPartCount> radius_m_{};
};

// ----- The installation -----

// The obstacles. FLNG ones are fixed in R_0, the others in R_m (obstacle_in_manifold_frame).
enum class Obstacle : int {
  FlngHull = 0,      // the FLNG hull: top face its deck, outboard face its side shell
  FlngDeckEdge,      // bulwark / guard rail along the FLNG's deck edge facing the LNGC
  FlngPedestal,      // the arm's pedestal between the deck and the arm foot (absent: foot on deck)
  LngcHull,          // the LNGC hull: deck and side shell
  LngcDeckEdge,      // bulwark / guard rail along the LNGC's deck edge facing the FLNG
  ManifoldPipework,  // envelope of the manifold's pipe, valves and supports behind the flange
  ManifoldFlange,    // the presentation flange (its face the plane y_m = 0)
  ManifoldNoGo,      // the volume in front of the flange face only the coupler may enter
};
inline constexpr int kObstacleCount = 8;
[[nodiscard]] const char* to_string(Obstacle obstacle) noexcept;
[[nodiscard]] constexpr bool obstacle_in_manifold_frame(Obstacle o) noexcept {
  return static_cast<int>(o) >= static_cast<int>(Obstacle::LngcHull);
}

// Boxes indexed by Obstacle: FLNG boxes in R_0, LNGC and manifold boxes in R_m [m].
struct InstallationGeometry {
  std::array<OrientedBox, kObstacleCount> boxes{};
  std::array<bool, kObstacleCount> present{};  // false: no such obstacle (never evaluated)

  [[nodiscard]] const OrientedBox& box(Obstacle o) const noexcept {
    return boxes[static_cast<std::size_t>(o)];
  }
  // Throws std::invalid_argument naming the obstacle: non-finite values, negative half extents,
  // a rotation that is not orthonormal, or a missing hull, flange or no-go volume.
  void validate() const;
};

// Main dimensions of a hull [m]: length, beam, freeboard (deck above the still waterline at the
// side) and draft.
struct HullDimensions {
  double length_m = 0.0;
  double beam_m = 0.0;
  double freeboard_m = 0.0;
  double draft_m = 0.0;
  void validate(const char* name) const;  // all finite and > 0; throws naming `name`
};
// The reference vessels of mla::sea at full scale (length, beam and draft of
// sea::reference_flng_hull / reference_lngc_hull; freeboards 16 m and 14 m, docs/sea.md).
[[nodiscard]] HullDimensions reference_flng_dimensions();
[[nodiscard]] HullDimensions reference_lngc_dimensions();

// The installation of a side-by-side scene. `layout` and the hulls at the model's scale (as in
// sea::Scene, e.g. froude_scaled); `scale` (> 0) scales the full-scale fittings (deck edges,
// pedestal width, manifold pipework, flange, no-go volume: docs/sim.md). The FLNG side facing
// the LNGC is the one nearest the arm foot; the LNGC side facing the FLNG is the one whose
// outward normal is nearest +y_m. Throws std::invalid_argument on bad dimensions (the arm foot
// outside the FLNG's beam, below its deck, the manifold outside the LNGC's beam or below its
// deck).
[[nodiscard]] InstallationGeometry installation_geometry(const sea::SceneLayout& layout,
                                                         const HullDimensions& flng,
                                                         const HullDimensions& lngc,
                                                         double scale);
// The reference installation for scenarios without a sea scene: the default side-by-side layout
// (sea::SideBySideParameters{}) of the reference vessels, every length multiplied by `scale`
// (the arm's kin::ArmModel::scale: 0.25 for the OLAF).
[[nodiscard]] InstallationGeometry reference_installation(double scale);

// ----- Evaluation -----

// The clearances of one pose [m] (signed distances, header comment). The pairs that must never
// touch: the arm (riser excluded: it is bolted to the deck) and the FLNG; the arm (coupler
// included) and the LNGC hull, deck edge and pipework; the arm except the coupler and the flange
// or the no-go volume. The coupler meets the flange and enters the no-go volume by design when
// flanging: those two are reported apart, for the caller to judge with the phase.
struct ClearanceReport {
  double flng_m = 0.0;              // arm (riser excluded) to FLNG hull, deck edge, pedestal
  double lngc_m = 0.0;              // arm to LNGC hull, deck edge, pipework (+ flange), coupler to
                                    // hull and deck edge
  double coupler_pipework_m = 0.0;  // coupler to the manifold's pipework behind the flange
  double arm_no_go_m = 0.0;         // arm except the coupler to the no-go volume
  double coupler_flange_m = 0.0;    // coupler to the presentation flange (0: touching the face)
  double coupler_no_go_m = 0.0;     // coupler to the no-go volume (<= 0: inside, magnitude: depth)
  bool coupler_in_no_go = false;    // coupler_no_go_m <= 0
  double minimum_m = 0.0;           // min(flng_m, lngc_m, coupler_pipework_m, arm_no_go_m): > 0
  ArmPart minimum_part = ArmPart::Riser;             // the arm part of the minimum
  Obstacle minimum_obstacle = Obstacle::FlngHull;    // the obstacle of the minimum
  Eigen::Vector3d minimum_arm_point_0_m = Eigen::Vector3d::Zero();       // witness on the arm, R_0
  Eigen::Vector3d minimum_obstacle_point_0_m = Eigen::Vector3d::Zero();  // witness on the obstacle, R_0
};

// The clearances for the true joint readings, the FLNG attitude (R_0 in R_r) and the manifold
// pose X_0m (R_m in R_0). Allocation-free and noexcept.
[[nodiscard]] ClearanceReport evaluate(const ArmCollisionModel& arm,
                                       const InstallationGeometry& installation,
                                       const kin::JointReadings& true_angles,
                                       const kin::FlngAttitude& attitude,
                                       const Eigen::Isometry3d& X_0m) noexcept;

// The phases in which the coupler meets the flange by design: approach, flanging, clamped,
// disconnecting.
[[nodiscard]] bool connecting_phase(connect::Phase phase) noexcept;

// The clearance the phase must keep [m]: the pairs that must never touch and, outside the
// connection itself (connecting_phase), the coupler to the flange and to the no-go volume in
// front of it. A coupler stopped in the no-go volume during the connection (or returning from
// there) is kept to the flange alone while `leaving_no_go` (until it has backed out to the
// pursuit distance): it entered by design, and it is on its way out. `what` names the coupler's
// obstacle ("manifold_flange", "manifold_no_go") when it is the smallest, else nullptr.
[[nodiscard]] double clearance_of_phase(const ClearanceReport& report, connect::Phase phase,
                                        bool leaving_no_go, const char** what) noexcept;

// The clearance the monitor alarms on [m]: clearance_of_phase without, in the connection
// itself, the coupler to the pipework behind the flange (at flanging the coupler is within
// the flange's depth of it by design; the coupler error and the clamp tolerance watch the
// coupler there, and the record keeps the pair).
[[nodiscard]] double monitored_clearance(const ClearanceReport& report, connect::Phase phase,
                                         bool leaving_no_go) noexcept;

}  // namespace mla::sim
