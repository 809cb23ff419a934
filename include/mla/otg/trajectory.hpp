// A jerk-limited trajectory in closed form: a sequence of constant-jerk segments. The state
// (position, velocity, acceleration, jerk) is exact at any time t, not only at sample instants.
// Fixed storage, no allocation: real-time safe.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "mla/otg/types.hpp"

namespace mla::otg {

// The profile families of the thesis' method (Ch. 4), as named by its decision table
// (Fig. 4.13): which stages of the acceleration-limited (AL) profile had to be adapted before
// filtering so that the filtered profile is time-optimal and jerk-limited.
enum class ProfileType : int {
  AtRest = 0,      // already at the target, at rest
  TypeI = 1,       // no adaptation: acceleration, velocity and deceleration all saturate
  TypeII = 2,      // cruise shorter than the filter (Tv < Tjv): vr lowered so that Tv = Tjv
  TypeIIIa = 3,    // acceleration stage shorter than its filter: ar lowered (Ta = Tja)
  TypeIIIb = 4,    // deceleration stage shorter than its filter: dr lowered (Td = Tjd, eq. 4.20)
  TypeIIIc = 5,    // both III-a and III-b
  TypeIVa = 6,     // II then III-a
  TypeIVb = 7,     // II then III-b
  TypeIVc = 8,     // II then III-c
  SignChange = 9,  // the direction changes during the first jerk phase (Sec. 4.2.2)
  FullStop = 10,   // the target is the full-stop position (Sec. 4.2.1)
  TimeFixed = 11,  // stretched to a prescribed duration (Sec. 4.4, axis synchronization)
};

[[nodiscard]] const char* to_string(ProfileType type) noexcept;

// What the generator decided, in the thesis' terms (all in the axis' units).
struct ProfileInfo {
  ProfileType type = ProfileType::AtRest;
  int direction = 0;            // s of eq. 4.6 / 4.14: sign of the cruise velocity
  double recovery_s = 0.0;      // duration of the stage that brought the start inside the limits
  double peak_acceleration = 0.0;  // ar after adaptation (signed)
  double cruise_velocity = 0.0;    // vr after adaptation (signed)
  double peak_deceleration = 0.0;  // dr after adaptation (signed)
  double sign_change_s = 0.0;      // Tp of Sec. 4.2.2 (SignChange only)
  // TimeFixed only: true when the thesis' stage scaling (eqs. 4.24-4.29) gave the profile,
  // false when the fallback (j_max kept in every stage, vr lowered) did.
  bool stage_scaling = false;
  // Time-fixed and synchronized trajectories: how long [s] the axis holds at rest on its target
  // before the end (it arrives early: no hold-free profile of the time-fixed families meets the
  // duration; the type is then TimeFixed or, when the profile is the optimum's, the optimum's).
  double hold_s = 0.0;
};

// One constant-jerk piece: starts at `t0` in state (p, v, a) and applies jerk `j`.
// (No default member initializers: a Trajectory's storage is left uninitialized beyond its
// segment count, so that creating one costs nothing; use Segment{} for a zeroed one.)
struct Segment {
  double t0;
  double duration;
  double p, v, a;
  double j;
};

class Trajectory {
 public:
  // Recovery (3) + first phase (3) + cruise (1) + braking (3), with margin.
  static constexpr std::size_t kMaxSegments = 12;

  Trajectory() = default;

  // Duration from the start state to the final state [s].
  [[nodiscard]] double duration() const noexcept { return duration_; }
  // State at time t in [0, duration] (clamped outside: the start state before 0, the final
  // state, at rest, after the end). O(log segments).
  [[nodiscard]] Sample at(double t) const noexcept;
  [[nodiscard]] State start() const noexcept { return start_; }
  [[nodiscard]] State end() const noexcept { return end_; }
  [[nodiscard]] const ProfileInfo& info() const noexcept { return info_; }
  [[nodiscard]] std::size_t segment_count() const noexcept { return count_; }
  [[nodiscard]] const Segment& segment(std::size_t i) const noexcept { return segments_[i]; }

  // Extremes of |v|, |a|, |j| over the whole trajectory (exact: the velocity extremum inside a
  // segment is included).
  [[nodiscard]] double max_abs_velocity() const noexcept;
  [[nodiscard]] double max_abs_acceleration() const noexcept;
  [[nodiscard]] double max_abs_jerk() const noexcept;
  // Lowest and highest position over the whole trajectory (exact: the extrema inside a segment,
  // where the velocity is zero, are included).
  void position_extremes(double& lowest, double& highest) const noexcept;

  // --- construction (used by the generators) ---
  void reset(const State& start) noexcept;
  // Appends a piece of `duration` seconds at jerk `jerk`; ignores non-positive durations.
  // Returns false when the storage is full.
  bool append(double duration, double jerk) noexcept;
  // Declares the end: the final state is set to (target, 0, 0) exactly (the integration error
  // of the segments, ~1e-15 relative, is not carried into the held final state).
  void finish(double target, const ProfileInfo& info) noexcept;
  // The whole construction in one pass, as reset(start), append(durations[i], jerks[i]) for
  // every i, then finish(target, info) (the generators' hot path: the running state stays in
  // registers). The spans have the same size. Returns false when the storage is full.
  bool assign(const State& start, std::span<const double> durations, std::span<const double> jerks,
              double target, const ProfileInfo& info) noexcept;

 private:
  std::array<Segment, kMaxSegments> segments_;  // the first count_ are meaningful
  std::size_t count_ = 0;
  double duration_ = 0.0;
  State start_{};
  State end_{};
  State cursor_{};  // state at the end of the last appended segment
  ProfileInfo info_{};
};

// Samples a trajectory at successive instants in O(1) per step (it remembers the segment).
class Sampler {
 public:
  explicit Sampler(const Trajectory& trajectory) noexcept : trajectory_(&trajectory) {}
  // State at time t >= the previous call's t (monotone time); O(1) amortized.
  [[nodiscard]] Sample at(double t) noexcept;

 private:
  const Trajectory* trajectory_;
  std::size_t index_ = 0;
};

// Constant-jerk integration of a state over dt (the 1/6 as a product: a division would set the
// latency of every sample).
[[nodiscard]] inline Sample integrate(double p, double v, double a, double j, double dt) noexcept {
  constexpr double kSixth = 1.0 / 6.0;
  return {p + dt * (v + dt * (a / 2.0 + dt * j * kSixth)), v + dt * (a + dt * j / 2.0), a + dt * j,
          j};
}

}  // namespace mla::otg
