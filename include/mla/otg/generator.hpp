// Online time-optimal jerk-limited trajectory generation by FIR filtering of adapted
// acceleration-limited profiles (thesis Ch. 4, eqs. 4.1-4.29).
//
// Every function here is real-time safe: closed form (with a bracketed, safeguarded root solve
// where the thesis uses a quartic or Newton-Raphson), no allocation, no exception, bounded
// work. On error the output trajectory is left untouched and the Status names the input.
#pragma once

#include <cstddef>
#include <span>

#include "mla/otg/trajectory.hpp"
#include "mla/otg/types.hpp"

namespace mla::otg {

// Time-optimal trajectory from `start` to rest at `target` (final velocity and acceleration
// zero) within `limits`.
//
// Method (thesis Sec. 4.1-4.2): the direction s = sign(target - q_stop) (eq. 4.6 / 4.14);
// the time-optimal acceleration-limited (AL) profile (Ta, Tv, Td, ar, vr, dr; eqs. 4.3-4.8)
// built on initial conditions corrected for the variable-length filter (eqs. 4.18-4.19); its
// adaptation (Type II, III-a/b/c, IV-a/b/c, Fig. 4.13-4.14) so that every filter fits inside its
// stage; the sign change during the first jerk phase (Sec. 4.2.2); then filtering with the
// switched lengths Tja, Tjv, Tjd (eq. 4.13), which gives a piecewise-constant-jerk profile.
//
// A start inside the limits (|a| <= a_max, and the velocity need not exceed v_max:
// |v + a|a|/(2 j_max)| <= v_max) gives the minimum-time profile of the third-order problem.
// A start outside is first brought inside by a jerk-limited stage (Sec. 4.3, eqs. 4.21-4.22):
// an acceleration beyond a_max is ramped back at j_max, then a velocity that is or will be
// beyond v_max is brought back to v_max as soon as possible (jerk at -s j_max, acceleration
// saturating at -s a_max), arriving with an acceleration no steeper than sqrt(4 j_max v_max)
// (else the natural velocity would be beyond -v_max: the jerk turns to +s j_max on the way).
// The stage ends inside the limits; its duration is in info().recovery_s. Every valid input
// (validate()) whose trajectory lasts at most kMaxDuration gets one.
[[nodiscard]] Status generate_time_optimal(const State& start, double target,
                                           const Limits& limits, Trajectory& out) noexcept;

// Jerk-limited full stop from any state (Sec. 4.2.1): the shortest profile that ends with zero
// velocity and acceleration, braking at most at d_max (an initial |a| beyond d_max is first
// ramped back at j_max). Used for the emergency stop.
[[nodiscard]] Status generate_full_stop(const State& start, const Limits& limits,
                                        Trajectory& out) noexcept;

// Position reached by the full stop from `state` (q_stop of eq. 4.14, with the acceleration
// limit a_max as used for the direction decision). No validation: inputs must be valid.
[[nodiscard]] double stop_position(const State& state, const Limits& limits) noexcept;

// Trajectory from `start` to rest at `target` that lasts exactly `duration` seconds, which must
// be at least the time-optimal duration (Sec. 4.4). The profile keeps the time-optimal structure
// (the thesis' stage scaling, eqs. 4.24-4.29, or jerk at j_max in every jerk phase with a lowered
// cruise velocity vr; the common case is a quadratic, the others a bracketed root solve). When
// the target is the full-stop position (or just beyond it) the longer durations stop, hold (and
// make the short move from rest). For a moving start, a few durations just above the optimum
// have no such profile (the target is too close to stretch the motion without reversing): the
// axis then arrives early and holds at rest on the target (info().hold_s). Every duration from
// the optimum on is therefore feasible; a shorter one is Result::InvalidDuration.
[[nodiscard]] Status generate_time_fixed(const State& start, double target, const Limits& limits,
                                         double duration, Trajectory& out) noexcept;

// Earliest duration >= `at_least` for which generate_time_fixed succeeds: max(at_least, the
// time-optimal duration) (every longer duration is feasible). Negative on invalid input.
[[nodiscard]] double earliest_feasible_duration(const State& start, double target,
                                                const Limits& limits, double at_least) noexcept;

// Synchronized multi-axis move (Sec. 4.4, eq. 4.23): every axis' trajectory lasts the duration
// of the slowest axis, the earliest duration every axis can meet (each meets every duration from
// its own optimum on; see generate_time_fixed). Spans have one element per axis; at most kMaxAxes
// axes. `duration` receives the common duration [s].
inline constexpr std::size_t kMaxAxes = 16;
[[nodiscard]] Status generate_synchronized(std::span<const State> starts,
                                           std::span<const double> targets,
                                           std::span<const Limits> limits,
                                           std::span<Trajectory> out, double& duration) noexcept;

// --- Options: discrete durations and phase synchronization ---

// How a synchronized move was synchronized.
enum class SyncMode : int {
  Time = 0,          // time synchronization (phase synchronization not asked for)
  Phase = 1,         // phase synchronization: every axis on one straight line in joint space
  TimeFallback = 2,  // phase synchronization asked for, not applicable: time synchronization
};

[[nodiscard]] const char* to_string(SyncMode mode) noexcept;

struct SyncOptions {
  // > 0: the duration is the smallest multiple of time_step [s] (e.g. 0.03, the PLC cycle) that
  // every axis can meet, so that the targets are reached exactly on a cycle; 0: no constraint.
  // Accepted: 0 or [kMinLimit, kMaxDuration] s (else Result::OutOfRange / NotFinite, field
  // "time_step").
  double time_step = 0.0;
  // Phase synchronization: when the start states are collinear with the move (every axis'
  // velocity and acceleration the same multiple of its distance to go, target - p; at rest is
  // the common case), every axis moves on the straight line from its start to its target: the
  // reference axis (the largest distance) is solved time-optimally under the limits of every
  // axis brought onto it (v_max_i |d_ref / d_i|, ...) and the others are its profile scaled by
  // d_i / d_ref. This duration can exceed the time-synchronized one (when different axes bound
  // different limits). Otherwise the move is time-synchronized and SyncMode::TimeFallback
  // reported. Collinearity is accepted to 1e-12 of the largest velocity / acceleration.
  bool phase = false;
  // Position ranges, one per axis (empty: none). Every axis' trajectory then stays inside its
  // range: an axis whose profile would leave it (a moving start that overshoots) first makes
  // its full stop, then the move from rest, and the common duration grows when that takes longer.
  // A phase-synchronized move that would leave a range is time-synchronized instead
  // (TimeFallback). When an axis cannot stop inside its range, every axis is given its full stop
  // and Result::PositionLimit is returned for that axis (see types.hpp).
  std::span<const PositionRange> ranges{};
};

struct SyncResult {
  double duration = 0.0;  // the common duration [s]
  SyncMode mode = SyncMode::Time;
};

// Time-optimal trajectory whose duration is the smallest multiple of `time_step` [s] at least
// the time-optimal duration (time_step as in SyncOptions; 0: generate_time_optimal itself).
[[nodiscard]] Status generate_time_optimal(const State& start, double target,
                                           const Limits& limits, double time_step,
                                           Trajectory& out) noexcept;

// Time-optimal trajectory that stays inside `range` [q_min, q_max] (the move and the recovery
// stage). When the time-optimal profile would leave it (a moving start that overshoots), the full
// stop then the time-optimal move from rest (not time-optimal overall, but inside). When even the
// full stop leaves the range (or the start is outside it): Result::PositionLimit with the full stop
// written to `out`, the stop that goes least far beyond the limit. A target outside the range, or
// an empty range, is Result::OutsideRange (output untouched).
[[nodiscard]] Status generate_time_optimal(const State& start, double target,
                                           const Limits& limits, const PositionRange& range,
                                           Trajectory& out) noexcept;

// generate_synchronized with options (discrete durations, phase synchronization, position
// ranges); a single axis is a synchronized move of one axis.
[[nodiscard]] Status generate_synchronized(std::span<const State> starts,
                                           std::span<const double> targets,
                                           std::span<const Limits> limits,
                                           const SyncOptions& options, std::span<Trajectory> out,
                                           SyncResult& result) noexcept;

}  // namespace mla::otg
