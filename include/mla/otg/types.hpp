// Basic types of the trajectory generator (thesis Ch. 4): kinematic limits, axis state, the
// status of a calculation. Units are those of the axis: m, m/s, m/s^2, m/s^3 for a linear axis,
// rad, rad/s, ... for a joint. Everything here is real-time safe (no allocation, no exception).
#pragma once

#include <string>

namespace mla::otg {

// Kinematic limits of one axis (all strictly positive and finite).
// `a_max` bounds the acceleration everywhere except during the final braking phase, which is
// bounded by `d_max` (thesis eq. 4.3: |a| <= amax for t < Ta + Tv, |a| <= dmax after). The final
// braking begins at the last instant before the end at which the acceleration is zero (the end
// of the cruise). A profile whose cruise velocity is zero (the target is the full-stop position
// of eq. 4.14: ProfileType::FullStop, or TimeFixed stopping then holding) brakes to rest within
// its first stage, bounded by a_max.
struct Limits {
  double v_max = 1.0;  // velocity bound |v| <= v_max
  double a_max = 1.0;  // acceleration bound before the final braking
  double d_max = 1.0;  // deceleration bound of the final braking
  double j_max = 1.0;  // jerk bound |j| <= j_max
};

// Kinematic state of one axis at an instant.
struct State {
  double p = 0.0;  // position
  double v = 0.0;  // velocity
  double a = 0.0;  // acceleration
};

// State plus the jerk applied at that instant (piecewise constant; right-continuous).
struct Sample {
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
  double j = 0.0;
};

// Outcome of a calculation. Negative values are errors; the output is then left untouched.
enum class Result : int {
  Ok = 0,
  NotFinite = -1,         // an input is NaN or infinite
  NonPositiveLimit = -2,  // a limit is zero or negative
  OutOfRange = -3,        // a magnitude is absurd (see kMaxMagnitude / kMinLimit)
  InvalidDuration = -4,   // a requested duration is negative, not finite, or too short
  CapacityExceeded = -5,  // more axes or segments than the fixed storage holds
  NoSolution = -6,        // the numerical safeguards failed (should not happen; reported)
  OutsideRange = -7,      // a position range is empty (q_min > q_max) or the target is outside
  // The start cannot stop inside its position range [q_min, q_max] (or is outside it): the
  // output is NOT left untouched but holds the safest alternative, the full stop (the stop that
  // goes least far); `value` is the position it reaches beyond the limit named by `field`.
  PositionLimit = -8,
};


// Bounds on accepted magnitudes, so that no intermediate quantity overflows or loses all
// precision: positions and limits up to 1e9, limits down to 1e-9, durations up to 1e9 s.
inline constexpr double kMaxMagnitude = 1e9;
inline constexpr double kMinLimit = 1e-9;
inline constexpr double kMaxDuration = 1e9;

// Position range [q_min, q_max] of an axis (a joint's travel, the axis' units: m or rad); the
// default is every accepted position.
struct PositionRange {
  double q_min = -kMaxMagnitude;
  double q_max = kMaxMagnitude;
};

// A calculation's result with the offending input named (a static string: "v_max", "target",
// "start.a", ...) and its value, so that the caller can report exactly what was wrong.
// [[nodiscard]]: a status must be checked (or explicitly discarded with a (void) cast).
struct [[nodiscard]] Status {
  Result result = Result::Ok;
  const char* field = "";
  double value = 0.0;
  int axis = -1;  // which axis of a multi-axis problem, -1 when not applicable

  [[nodiscard]] bool ok() const noexcept { return result == Result::Ok; }
};

// A message for people, e.g. "axis 2: j_max = -1 must be positive". Allocates: not real-time.
[[nodiscard]] std::string describe(const Status& status);

// Checks a start state, a target and limits; returns the first problem found.
[[nodiscard]] Status validate(const State& start, double target, const Limits& limits) noexcept;
[[nodiscard]] Status validate(const Limits& limits) noexcept;
// Checks a position range (finite, within kMaxMagnitude, q_min <= q_max) and that the target lies
// in it.
[[nodiscard]] Status validate(const PositionRange& range, double target) noexcept;

}  // namespace mla::otg
