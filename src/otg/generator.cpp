#include "mla/otg/generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "profile_parts.hpp"

namespace mla::otg {
namespace {

using detail::first_stage;
using detail::Motion;
using detail::natural_velocity;
using detail::Pieces;
using detail::run;
using detail::solve_bracketed;

constexpr double kInf = std::numeric_limits<double>::infinity();

// One axis' problem seen in the frame of a direction s (every signed quantity multiplied by s),
// so that every profile below is written for a positive cruise velocity.
struct Frame {
  double v0, a0, distance;  // start velocity and acceleration, target - start position
  double V, A, D, J;        // limits
  double tolerance;         // position tolerance of the root solves
};

Frame make_frame(int s, const Motion& m, double target, const Limits& l) {
  const double distance = s * (target - m.p);
  return {s * m.v, s * m.a, distance, l.v_max, l.a_max, l.d_max, l.j_max,
          1e-15 * std::fabs(distance) + 1e-300};
}

// Durations [s] of the stages of an AL profile (Sec. 4.1): acceleration Ta, cruise Tv and
// deceleration Td, and the deceleration filter length Tjd; the jerk-limited profile lasts
// Ta + Tv + Td + Tjd.
struct AlStages {
  double ta = 0.0, tv = 0.0, td = 0.0, tjd = 0.0;
};

// The candidate profile of one family: pieces after the recovery stage, and its description.
struct Candidate {
  Pieces pieces;
  double time = kInf;
  ProfileInfo info;
  AlStages stages;  // family 1 (build_f1) only
};

// --- Family 1: first stage to a cruise velocity vp >= 0, cruise, final braking (Types I-IV).

double f1_displacement(const Frame& f, double vp) noexcept {
  return detail::first_stage_metrics(f.v0, f.a0, vp, f.J, f.A).displacement +
         detail::braking_metrics(vp, f.J, f.D).displacement;
}

// f1_displacement and its derivative w.r.t. vp.
double f1_displacement(const Frame& f, double vp, double& rate) noexcept {
  const detail::StageMetrics first = detail::first_stage_metrics(f.v0, f.a0, vp, f.J, f.A);
  const detail::StageMetrics brake = detail::braking_metrics(vp, f.J, f.D);
  rate = first.displacement_rate + brake.displacement_rate;
  return first.displacement + brake.displacement;
}

// Constants of the displacement of the first stage when it saturates at A with jerk +J first:
// d_first(v) = v^2/(2A) + v A/(2J) + gamma (derived by integrating the three pieces).
double saturated_first_stage_offset(const Frame& f) noexcept {
  const double t1 = (f.A - f.a0) / f.J;
  const double v1 = f.v0 + (f.A * f.A - f.a0 * f.a0) / (2.0 * f.J);
  const double d1 = t1 * (f.v0 + t1 * (f.a0 / 2.0 + t1 * f.J / 6.0));
  return d1 - v1 * v1 / (2.0 * f.A) - f.A * f.A * f.A / (24.0 * f.J * f.J);
}

// True when, at cruise velocity vp, the first stage ramps up first and saturates at A and the
// braking saturates at D: the case where the displacement is a quadratic in vp.
bool both_stages_saturate(const Frame& f, double vp) noexcept {
  return vp >= natural_velocity(f.v0, f.a0, f.J) &&
         f.J * (vp - f.v0) + 0.5 * f.a0 * f.a0 >= f.A * f.A && vp * f.J >= f.D * f.D;
}

ProfileType classify(bool cruise, bool first_saturated, bool brake_saturated) noexcept {
  if (cruise) {
    if (first_saturated) return brake_saturated ? ProfileType::TypeI : ProfileType::TypeIIIb;
    return brake_saturated ? ProfileType::TypeIIIa : ProfileType::TypeIIIc;
  }
  if (first_saturated) return brake_saturated ? ProfileType::TypeII : ProfileType::TypeIVb;
  return brake_saturated ? ProfileType::TypeIVa : ProfileType::TypeIVc;
}

// Builds family 1 at cruise velocity vp with `cruise_s` seconds of cruise, from its two stages
// (first_stage_metrics and braking_metrics at vp).
void build_f1(int s, double vp, double cruise_s, const detail::StageMetrics& first,
              const detail::StageMetrics& brake, Candidate& c) noexcept {
  c.pieces.count = 0;
  first.append_to(c.pieces);
  c.pieces.add(cruise_s, 0.0);
  brake.append_to(c.pieces);
  c.time = first.time + cruise_s + brake.time;
  c.info = {};
  c.info.type = vp == 0.0 ? ProfileType::FullStop
                          : classify(cruise_s > 0.0, first.saturated, brake.saturated);
  c.info.direction = s;
  c.info.cruise_velocity = s * vp;
  c.info.peak_acceleration = s * first.peak;
  c.info.peak_deceleration = s * brake.peak;
  c.stages = {first.ramp_in + first.hold, first.ramp_out + cruise_s, brake.ramp_in + brake.hold,
              brake.ramp_in};
}

void build_f1(const Frame& f, int s, double vp, double cruise_s, Candidate& c) noexcept {
  build_f1(s, vp, cruise_s, detail::first_stage_metrics(f.v0, f.a0, vp, f.J, f.A),
           detail::braking_metrics(vp, f.J, f.D), c);
}

// Family 1 in direction s, cruise velocity in [v_low, V] (the displacement is increasing
// there). False when the target is out of the family's range.
bool family1(const Frame& f, int s, Candidate& c) noexcept {
  const double vn = natural_velocity(f.v0, f.a0, f.J);
  if (vn > f.V * (1.0 + 1e-9)) return false;
  const double v_low = std::clamp(vn, 0.0, f.V);  // (rounding may put vn a hair above V)
  const detail::StageMetrics first_high = detail::first_stage_metrics(f.v0, f.a0, f.V, f.J, f.A);
  const detail::StageMetrics brake_high = detail::braking_metrics(f.V, f.J, f.D);
  const double d_high = first_high.displacement + brake_high.displacement;
  if (f.distance >= d_high) {  // cruise at v_max (Types I, III)
    build_f1(s, f.V, (f.distance - d_high) / f.V, first_high, brake_high, c);
    return true;
  }
  const double d_low = f1_displacement(f, v_low);
  if (f.distance < d_low) return false;
  // Type II: both stages saturated, the displacement is a quadratic in vp (eq. 4.8's analogue).
  const double alpha = 1.0 / (2.0 * f.A) + 1.0 / (2.0 * f.D);
  const double beta = (f.A + f.D) / (2.0 * f.J);
  const double rhs = f.distance - saturated_first_stage_offset(f);
  double vp = -1.0;
  if (rhs > 0.0) {
    const double root = 2.0 * rhs / (beta + std::sqrt(beta * beta + 4.0 * alpha * rhs));
    if (root >= v_low && root <= f.V && both_stages_saturate(f, root)) vp = root;
  }
  if (vp < 0.0) {  // Types IV-a/b/c: safeguarded Newton-Raphson (the thesis' quartic / Newton)
    // In x = sqrt(vp - v_low): near v_low the first stage's peak, and so the displacement, grow
    // as sqrt(vp - v_low) (an infinite slope in vp, which leaves a residue of sqrt(ulp) in the
    // position); in x they are smooth.
    vp = v_low + detail::square(detail::solve_newton(
                     [&](double x, double& rate) {
                       const double e = f1_displacement(f, v_low + x * x, rate) - f.distance;
                       rate *= 2.0 * x;
                       return e;
                     },
                     0.0, std::sqrt(f.V - v_low), d_low - f.distance, d_high - f.distance,
                     f.tolerance));
    vp = std::min(vp, f.V);
    // vp itself is quantized (an ulp of vp is a large step of x near v_low): the root is taken
    // on the side that falls short, and the remainder is covered by a cruise at vp.
    double room = f.distance - f1_displacement(f, vp);
    for (int k = 0; k < 8 && room < 0.0 && vp > v_low; ++k) {
      vp = std::max(v_low, std::nextafter(vp, 0.0));
      room = f.distance - f1_displacement(f, vp);
    }
    build_f1(f, s, vp, 0.0, c);
    if (room > f.tolerance && vp > 0.0 && room / vp <= 1e-6 * c.time) {
      build_f1(f, s, vp, room / vp, c);
    }
    return true;
  }
  build_f1(f, s, vp, 0.0, c);
  return true;
}

// Double deceleration (tried first when a_max > d_max, as a last family otherwise): the first
// stage brakes at up to a_max down to a
// cruise velocity vp in [0, vn) below the natural velocity vn, then the final braking at d_max
// follows. The displacement is not monotone on [0, vn]: it is split at its extremum (golden
// section) and each monotone part that contains the target gives a candidate; the faster wins.
bool double_deceleration(const Frame& f, int s, Candidate& c) noexcept {
  const double vn = natural_velocity(f.v0, f.a0, f.J);
  if (!(vn > 0.0)) return false;
  auto d = [&](double v) { return f1_displacement(f, v); };
  // Extremum of d on [0, vn] (golden section on -|d - d(0)| ... unimodal in practice).
  const double d0 = d(0.0), dn = d(std::min(vn, f.V));
  const double hi_v = std::min(vn, f.V);
  double a = 0.0, b = hi_v;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  const bool look_for_max = d(0.5 * hi_v) > 0.5 * (d0 + dn);
  auto score = [&](double v) { return look_for_max ? -d(v) : d(v); };
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1v = score(x1), f2v = score(x2);
  for (int i = 0; i < 60; ++i) {
    if (f1v < f2v) {
      b = x2; x2 = x1; f2v = f1v; x1 = b - g * (b - a); f1v = score(x1);
    } else {
      a = x1; x1 = x2; f1v = f2v; x2 = a + g * (b - a); f2v = score(x2);
    }
  }
  const double v_ext = 0.5 * (a + b);
  const double d_ext = d(v_ext);
  bool found = false;
  Candidate trial;
  for (auto [lo, hi, d_lo, d_hi] : {std::array{0.0, v_ext, d0, d_ext},
                                    std::array{v_ext, hi_v, d_ext, dn}}) {
    const double e_lo = d_lo - f.distance, e_hi = d_hi - f.distance;
    if (hi <= lo || (e_lo > 0.0) == (e_hi > 0.0)) continue;
    double vp = solve_bracketed([&](double v) { return d(v) - f.distance; }, lo, hi, e_lo,
                                e_hi, f.tolerance);
    // As in family1: the side of the root that falls short, the remainder as a cruise.
    const double short_end = e_lo < 0.0 ? lo : hi;
    double room = f.distance - d(vp);
    for (int k = 0; k < 8 && room < 0.0 && vp != short_end; ++k) {
      vp = std::nextafter(vp, short_end);
      room = f.distance - d(vp);
    }
    build_f1(f, s, vp, 0.0, trial);
    if (room > f.tolerance && vp > 0.0 && room / vp <= 1e-6 * trial.time) {
      build_f1(f, s, vp, room / vp, trial);
    }
    if (!found || trial.time < c.time) c = trial;
    found = true;
  }
  return found;
}

// --- Family 2 (Sec. 4.2.2): the direction changes during the first jerk phase. With a0 < 0 and
// a natural velocity >= 0, jerk +J for Tp seconds, then the full stop braking at d_max.

double f2_displacement(const Frame& f, double tp, Pieces* pieces) noexcept {
  // Jerk +J for tp from (0, v0, a0), then the full stop.
  const double a1 = f.a0 + f.J * tp;
  const double v1 = f.v0 + tp * (f.a0 + tp * f.J / 2.0);
  const double p1 = tp * (f.v0 + tp * (f.a0 / 2.0 + tp * f.J / 6.0));
  if (pieces) {
    pieces->count = 0;
    pieces->add(tp, f.J);
    first_stage(v1, a1, 0.0, f.J, f.D, *pieces);
  }
  return p1 + detail::first_stage_metrics(v1, a1, 0.0, f.J, f.D).displacement;
}

bool family2(const Frame& f, int s, Candidate& c) noexcept {
  if (!(f.a0 < 0.0) || natural_velocity(f.v0, f.a0, f.J) < 0.0) return false;
  const double t_max = -f.a0 / f.J;
  const double t_min = std::max(0.0, (-f.D - f.a0) / f.J);
  if (t_min > t_max) return false;
  const double p_low = f2_displacement(f, t_min, nullptr);
  const double p_high = f2_displacement(f, t_max, nullptr);
  if (f.distance < p_low || f.distance > p_high) return false;
  const double tp =
      solve_bracketed([&](double t) { return f2_displacement(f, t, nullptr) - f.distance; },
                      t_min, t_max, p_low - f.distance, p_high - f.distance, f.tolerance);
  (void)f2_displacement(f, tp, &c.pieces);
  c.time = c.pieces.total_time();
  c.info = {};
  c.info.type = ProfileType::SignChange;
  c.info.direction = s;
  c.info.sign_change_s = tp;
  c.info.peak_acceleration = s * (f.a0 + f.J * tp);
  double a = f.a0, d_peak = 0.0;
  for (int i = 0; i < c.pieces.count; ++i) {
    a += c.pieces.duration[i] * c.pieces.jerk[i];
    d_peak = std::fabs(a) > std::fabs(d_peak) ? a : d_peak;
  }
  c.info.peak_deceleration = s * d_peak;
  return true;
}

// --- Recovery stage (Sec. 4.3, eqs. 4.21-4.22): bring a start outside the limits inside.
//
// Inside means |a| <= a_max, |v| <= v_max and a natural velocity |v + a|a|/(2 j_max)| <= v_max
// (the velocity need never leave the bound). An acceleration beyond a_max is first ramped back
// at j_max. Then, in the frame of the excess s (the natural velocity's when it is beyond v_max,
// eq. 4.21, else the velocity's), the velocity is brought to v_max as soon as possible:
// - eq. 4.22, jerk -j_max (the acceleration saturating at -a_max) until v = v_max, when the
//   acceleration reached then is small enough for the state to be inside (natural velocity
//   v_max - a^2/(2 j_max) >= -v_max, i.e. a^2 <= 4 j_max v_max);
// - else (a steep arrival would throw the natural velocity beyond -v_max: the thesis' stage
//   alone does not bring the state inside) jerk -j_max, then +j_max, so that the velocity
//   reaches v_max just as the acceleration reaches -q = -sqrt(4 j_max v_max): the earliest
//   arrival at v_max that is inside, as the arrival time falls with |a| up to the pure stage's.
// One stage suffices: its end is inside by construction (up to rounding, which the families
// tolerate). At most 3 pieces (the acceleration ramp merges into the stage's first ramp when
// their jerks agree).
Motion recover(const State& start, const Limits& l, Pieces& out) noexcept {
  const double J = l.j_max, A = l.a_max, V = l.v_max;
  const auto apply = [&out](Motion m, double duration, double jerk) {
    Pieces one;
    one.add(duration, jerk);
    if (out.count > 0 && out.jerk[out.count - 1] == jerk && duration > 0.0) {
      out.duration[out.count - 1] += duration;  // one ramp, not two
    } else {
      out.add(duration, jerk);
    }
    return run(one, m);
  };
  Motion m{start.p, start.v, start.a};
  if (std::fabs(m.a) > A) m = apply(m, (std::fabs(m.a) - A) / J, m.a > 0.0 ? -J : J);
  const double tol = 1e-12 * V;
  const double vn = natural_velocity(m.v, m.a, J);
  double s = 0.0;
  if (std::fabs(vn) > V + tol) {
    s = vn > 0.0 ? 1.0 : -1.0;
  } else if (std::fabs(m.v) > V + tol) {
    s = m.v > 0.0 ? 1.0 : -1.0;
  } else {
    return m;
  }
  // In the frame s: a natural velocity beyond V, or a velocity beyond V with the natural one
  // inside (then a < 0); in both cases the velocity falls through V under jerk -J.
  const double a = s * m.a, v = s * m.v;
  const double disc = std::max(a * a + 2.0 * J * (v - V), 0.0);
  const double q = std::sqrt(4.0 * J * V);
  const double arrival = std::sqrt(disc);  // |a| on reaching V under jerk -J, unsaturated
  if (std::min(arrival, A) <= q) {         // eq. 4.22
    if (arrival <= A) {
      m = apply(m, (a + arrival) / J, -s * J);
    } else {  // the deceleration saturates at -s a_max before the velocity is back
      const double t1 = (a + A) / J;
      const double v1 = v + (a * a - A * A) / (2.0 * J);
      m = apply(m, t1, -s * J);
      m = apply(m, (v1 - V) / A, 0.0);
    }
    return m;
  }
  // Arrival at (V, -q): -J down to -p, +J back up to -q; the velocity change fixes p
  // ((a^2 - p^2) + (q^2 - p^2) = 2 J (V - v)), with a hold at -A when p would exceed it.
  const double p = std::sqrt(0.5 * (a * a + q * q + 2.0 * J * (v - V)));
  if (p <= A) {
    m = apply(m, (a + p) / J, -s * J);
    m = apply(m, (p - q) / J, s * J);
  } else {
    m = apply(m, (a + A) / J, -s * J);
    m = apply(m, (v - V + (a * a + q * q - 2.0 * A * A) / (2.0 * J)) / A, 0.0);
    m = apply(m, (A - q) / J, s * J);
  }
  return m;
}

// What solve_time_optimal found on the way that the time-fixed plan uses again.
struct OptimumDetails {
  Motion after_recovery;
  int recovery_count = 0;           // how many of the pieces form the recovery stage
  double stop_displacement = kInf;  // f1_displacement(up frame, 0) where computed, else kInf
  AlStages stages;                  // of the optimum, when it is a family-1 profile
};

// Core of generate_time_optimal, after validation: fills pieces (recovery included), info.
bool solve_time_optimal(const State& start, double target, const Limits& l, Pieces& pieces,
                        ProfileInfo& info, OptimumDetails& details) noexcept {
  pieces.count = 0;
  const Motion m = recover(start, l, pieces);
  details.after_recovery = m;
  details.recovery_count = pieces.count;
  const double recovery_s = pieces.total_time();
  if (m.v == 0.0 && m.a == 0.0 && target == m.p) {
    info = {};
    info.recovery_s = recovery_s;
    return true;
  }
  Candidate best, c;
  const Frame up = make_frame(1, m, target, l);
  if (l.a_max == l.d_max) {
    // Direction from the full-stop position (eq. 4.14); then exactly one family applies.
    const double d_stop = f1_displacement(up, 0.0);
    details.stop_displacement = d_stop;
    const int s = up.distance >= d_stop ? 1 : -1;
    const Frame f = s > 0 ? up : make_frame(-1, m, target, l);
    // Within a few ulps of the positions, the target is the full-stop position (eq. 4.14).
    const double ulps = 8.0 * 2.2e-16 * (std::fabs(m.p) + std::fabs(target) + std::fabs(d_stop));
    if (std::fabs(up.distance - d_stop) <= ulps) {
      build_f1(f, s, 0.0, 0.0, best);
    } else if (!family1(f, s, best) && !family2(f, s, best)) {  // F2 ranges below F1's
      return false;
    }
  } else {
    // Asymmetric limits: the ranges of the families overlap; the fastest one is kept.
    for (int s : {1, -1}) {
      const Frame f = s > 0 ? up : make_frame(-1, m, target, l);
      if (family1(f, s, c) && c.time < best.time) best = c;
      if (family2(f, s, c) && c.time < best.time) best = c;
      if (l.d_max < l.a_max && double_deceleration(f, s, c) && c.time < best.time) best = c;
    }
    // With d_max > a_max the double deceleration is never the fastest where another family
    // applies, but it alone reaches the targets between the full-stop position and the reach of
    // family 1 when the start brakes towards a natural velocity of the other sign.
    for (int s : {1, -1}) {
      if (best.time < kInf || !(l.d_max > l.a_max)) break;
      const Frame f = s > 0 ? up : make_frame(-1, m, target, l);
      if (double_deceleration(f, s, c) && c.time < best.time) best = c;
    }
    if (!(best.time < kInf)) return false;
  }
  pieces.append(best.pieces, best.info.direction);
  details.stages = best.stages;
  info = best.info;
  info.recovery_s = recovery_s;
  return true;
}

// A profile that did not fit its fixed storage is reported, never emitted incomplete.
Status capacity_status(const Pieces& pieces) noexcept {
  if (pieces.overflowed) return {Result::CapacityExceeded, "segments", pieces.total_time()};
  return {};
}

void emit(const State& start, double target, const Pieces& pieces, const ProfileInfo& info,
          Trajectory& out) noexcept {
  const auto count = static_cast<std::size_t>(pieces.count);
  (void)out.assign(start, std::span(pieces.duration).first(count),
                   std::span(pieces.jerk).first(count), target, info);
}

Status duration_status(double duration) noexcept {
  if (!std::isfinite(duration) || duration > kMaxDuration) {
    return {Result::OutOfRange, "duration", duration};
  }
  return {};
}

// --- Time-fixed profiles (Sec. 4.4): family 1 with a lowered cruise velocity.

// The stretch of family 1 (cruise velocity v lowered below the optimum's) in the frame of its
// direction s. Velocities at or above the natural velocity v_mid form the upper region, where
// the cruise is never negative; below v_mid the first stage brakes, and when the target is just
// beyond the full-stop position some of those velocities overshoot it: the feasible durations
// are then [t_low, t_mid] (upper region) and [t_b, infinity) (velocities up to v_b below).
// When the target is the full-stop position itself, no cruise velocity below v_mid fits; the
// lower region is then the full stop followed by a hold at the target (durations from t_b, the
// stop's, on).
struct TimeFixedPlan {
  Frame frame;
  int s = 1;
  double v_top = 0.0, v_mid = 0.0, v_b = 0.0;
  double t_low = kInf, t_mid = kInf, t_b = kInf;
  bool upper = false;
  bool mid_ready = false;    // t_mid computed (upper_region_end)
  bool lower_ready = false;  // v_b and t_b computed (plan_lower_region)
  bool hold_at_stop = false;  // the lower region is the full stop and a hold (v_b = 0)
  bool scalable = false;     // the optimum is family 1 with a rising first stage (eq. 4.24)
  AlStages optimum_stages;   // the optimum's (scalable only)
};

double cruise_room(const Frame& f, double v) noexcept { return f.distance - f1_displacement(f, v); }

// How far a stretched profile's end may miss the target (a cruise may be this much negative).
double position_tolerance(const Frame& f) noexcept {
  return f.tolerance + 1e-12 * std::fabs(f.distance);
}

// Duration of family 1 at cruise velocity v filling the distance with cruise.
double stretched_duration(const Frame& f, double v, Pieces* pieces) noexcept {
  const detail::StageMetrics first = detail::first_stage_metrics(f.v0, f.a0, v, f.J, f.A);
  const detail::StageMetrics brake = detail::braking_metrics(v, f.J, f.D);
  const double cruise = (f.distance - first.displacement - brake.displacement) / v;
  if (pieces) {
    pieces->count = 0;
    first.append_to(*pieces);
    pieces->add(cruise, 0.0);
    brake.append_to(*pieces);
  }
  return first.time + brake.time + cruise;
}

// `optimum` and `optimum_s` (its duration after the recovery stage) describe the time-optimal
// solution: when it is a family-1 profile of the upper region, it is the top of the stretch.
// `stop_displacement` is f1_displacement(up frame, 0) when already known, else kInf.
bool plan_time_fixed(const Motion& m, double target, const Limits& l, const ProfileInfo& optimum,
                     double optimum_s, double stop_displacement, TimeFixedPlan& plan) noexcept {
  const Frame up = make_frame(1, m, target, l);
  const double d_stop = stop_displacement < kInf ? stop_displacement : f1_displacement(up, 0.0);
  plan.s = up.distance >= d_stop ? 1 : -1;
  plan.frame = plan.s > 0 ? up : make_frame(-1, m, target, l);
  const Frame& f = plan.frame;
  plan.v_mid = std::clamp(natural_velocity(f.v0, f.a0, f.J), 0.0, f.V);
  const bool family1_optimum =
      optimum.type >= ProfileType::TypeI && optimum.type <= ProfileType::TypeIVc &&
      optimum.direction == plan.s && plan.s * optimum.cruise_velocity >= plan.v_mid;
  if (family1_optimum) {
    plan.upper = true;
    plan.v_top = plan.s * optimum.cruise_velocity;
    plan.t_low = optimum_s;
    plan.scalable = plan.v_top > 0.0;
  } else if (cruise_room(f, f.V) >= 0.0) {
    plan.upper = true;
    plan.v_top = f.V;
  } else if (const double room_mid = cruise_room(f, plan.v_mid); room_mid >= 0.0) {
    plan.upper = true;
    plan.v_top = solve_bracketed([&](double v) { return -cruise_room(f, v); }, plan.v_mid, f.V,
                                 -room_mid, -cruise_room(f, f.V), f.tolerance);
  }
  // The target at the full-stop position with a natural velocity not ahead: the upper region
  // is the velocity 0 alone.
  // (evaluated only where it decides: not in the common case, a family-1 optimum above v_mid)
  const auto at_stop = [&f] { return std::fabs(cruise_room(f, 0.0)) <= position_tolerance(f); };
  if (plan.upper && (!(plan.v_top > 0.0) || (!(plan.v_mid > 0.0) && at_stop()))) {
    plan.upper = false;
    plan.scalable = false;
  }
  if (plan.upper && !(plan.t_low < kInf)) plan.t_low = stretched_duration(f, plan.v_top, nullptr);
  if (!plan.upper && at_stop()) {
    // The target is the full-stop position, and no cruise velocity fits: stop, then hold.
    plan.lower_ready = true;
    plan.hold_at_stop = true;
    plan.t_b = detail::first_stage_metrics(f.v0, f.a0, 0.0, f.J, f.A).time;
    return true;
  }
  return plan.upper || plan.v_mid > 0.0;
}

// t_mid, the longest duration of the upper region; computed on demand, as only the fallback
// (lowered vr) needs it.
double upper_region_end(TimeFixedPlan& plan) noexcept {
  if (!plan.mid_ready) {
    plan.mid_ready = true;
    plan.t_mid =
        plan.upper && plan.v_mid > 0.0 ? stretched_duration(plan.frame, plan.v_mid, nullptr) : kInf;
  }
  return plan.t_mid;
}

// The lower region, computed when a duration beyond the upper region is asked for: the
// velocities (0, v_b] over which the cruise is never negative, found by scanning up from 0
// (where the profile is the full stop, which fits) to the first velocity that overshoots.
// Conservative: feasible velocities above a gap are not used.
void plan_lower_region(TimeFixedPlan& plan) noexcept {
  if (plan.lower_ready) return;
  plan.lower_ready = true;
  const Frame& f = plan.frame;
  plan.v_b = 0.0;
  if (!(plan.v_mid > 0.0)) return;
  constexpr int kGrid = 32;
  double v_prev = 0.0, room_prev = cruise_room(f, 0.0);
  if (room_prev <= position_tolerance(f)) {  // the target is the full-stop position
    plan.hold_at_stop = true;
    plan.t_b = detail::first_stage_metrics(f.v0, f.a0, 0.0, f.J, f.A).time;
    return;
  }
  plan.v_b = plan.v_mid;
  // Cheap sufficient test: below v_mid the velocity never exceeds max(v0, v_mid), the first
  // stage lasts at most as long as the full stop's, and the braking covers at most its
  // distance from v_mid. When even that bound fits, the whole region fits: no scan.
  const double bound = std::max(f.v0, plan.v_mid) *
                           detail::first_stage_metrics(f.v0, f.a0, 0.0, f.J, f.A).time +
                       detail::braking_metrics(plan.v_mid, f.J, f.D).displacement;
  if (f.distance >= bound) {
    plan.t_b = stretched_duration(f, plan.v_b, nullptr);
    return;
  }
  for (int i = 1; i <= kGrid; ++i) {
    const double v = plan.v_mid * i / kGrid * (i == kGrid ? 1.0 - 1e-12 : 1.0);
    const double room = cruise_room(f, v);
    if (room < 0.0) {
      plan.v_b = solve_bracketed([&](double x) { return -cruise_room(f, x); }, v_prev, v,
                                 -room_prev, -room, f.tolerance);
      break;
    }
    v_prev = v;
    room_prev = room;
  }
  plan.t_b = plan.v_b > 0.0 ? stretched_duration(f, plan.v_b, nullptr) : kInf;
}

// The stage durations of the thesis' time-fixed profile (Sec. 4.4, eq. 4.24): the optimum's
// AL stages Ta, Tv, Td scaled by alpha = (T - Tjd) / (Ta + Tv + Td), the deceleration filter
// length Tjd kept (Fig. 4.16). False when alpha < 1 or there is no deceleration stage.
bool scale_stages(const TimeFixedPlan& plan, double duration, AlStages& out) noexcept {
  const AlStages& o = plan.optimum_stages;
  const double alpha = (duration - o.tjd) / (o.ta + o.tv + o.td);
  out = {alpha * o.ta, alpha * o.tv, alpha * o.td, o.tjd};
  return out.td > 0.0 && alpha >= 1.0;
}

// One branch of the scaled profile, by the signs of the jerk in its two first ramps: the
// acceleration goes from a0 to ar at jerk s1 J (s1 = sign(ar - a0)), holds ar until Ta, goes
// back to 0 at jerk -s2 J (s2 = sign(ar)), the cruise lasts until Ta + Tv, then the braking
// (ramps of Tjd to dr and back, dr = -vr / Td: the velocity closes). The thesis' profile is
// the branch s1 = s2 = 1 (ar >= a0, ar >= 0); the others cover moving starts stretched so
// far that ar must fall below a0 (s1 = -1) or below 0, a first stage that brakes (s2 = -1).
struct ScalingBranch {
  double s1 = 1.0, s2 = 1.0;
  double lo = 0.0, hi = 0.0;  // interval of ar [m/s^2] where the signs hold
};

// Cruise velocity vr(ar) of a branch: v0 + the area of the first stage's acceleration.
double scaled_cruise_velocity(const Frame& f, const AlStages& st, const ScalingBranch& b,
                              double ar) noexcept {
  return f.v0 - b.s1 * f.a0 * f.a0 / (2.0 * f.J) +
         ar * (st.ta + b.s1 * f.a0 / f.J + (b.s2 - b.s1) * ar / (2.0 * f.J));
}

// Appends the pieces of a branch at ar to p, their jerks multiplied by `sign` (+1: in the
// frame of the plan's direction s; s: in the axis' frame).
void build_scaled(const Frame& f, const AlStages& st, const ScalingBranch& b, double ar, double dr,
                  double sign, Pieces& p) noexcept {
  const double t1 = b.s1 * (ar - f.a0) / f.J, t2 = b.s2 * ar / f.J;
  const double j_brake = sign * dr / st.tjd;
  p.add(t1, sign * b.s1 * f.J);
  p.add(st.ta - t1, 0.0);
  p.add(t2, -sign * b.s2 * f.J);
  p.add(st.tv - t2, 0.0);
  p.add(st.tjd, j_brake);
  p.add(st.td - st.tjd, 0.0);
  p.add(st.tjd, -j_brake);
}

// End position minus distance of a branch as a polynomial c2 ar^2 + c1 ar + c0. It is exactly
// quadratic (eq. 4.29; the cubic terms of the ramps cancel): with S = Ta + Tv + T and
// R = 2 Tv + Td + Tjd,
//   P(ar) = -(s1 S - s2 R + 2 a0/J) / (4J) ar^2 + (Ta (Ta + R) + s1 a0 S/J + a0^2/J^2) / 2 ar
//           + v0 S/2 - s1 a0^2 S/(4J) - a0^3/(6J^2) - distance
// (obtained by integrating (T - t) a(t) over the trapezoids of the acceleration).
struct Quadratic {
  double c2 = 0.0, c1 = 0.0, c0 = 0.0;
  double scale = 0.0;  // sum of the magnitudes of the terms that make up c0
  [[nodiscard]] double at(double x) const noexcept { return c0 + x * (c1 + x * c2); }
  // Sum of the magnitudes of the terms of at(x): its rounding error is a few 1e-16 of this.
  [[nodiscard]] double magnitude(double x) const noexcept {
    return scale + std::fabs(x) * (std::fabs(c1) + std::fabs(x * c2));
  }
};

// P(ar) of every branch, split into the parts common to the branches and the parts that
// change sign with s1 or s2.
struct ScaledEndPosition {
  Quadratic common, with_s1;
  double c2_with_s2 = 0.0;
  double scale = 0.0;  // Quadratic::scale

  ScaledEndPosition(const Frame& f, const AlStages& st) noexcept {
    const double J = f.J, a0 = f.a0, a0_j = a0 / J;
    const double T = st.ta + st.tv + st.td + st.tjd;
    const double S = st.ta + st.tv + T, R = 2.0 * st.tv + st.td + st.tjd;
    common = {-a0_j / (2.0 * J), 0.5 * (st.ta * (st.ta + R) + a0_j * a0_j),
              f.v0 * S / 2.0 - a0 * a0_j * a0_j / 6.0 - f.distance};
    with_s1 = {-S / (4.0 * J), 0.5 * a0_j * S, -a0 * a0_j * S / 4.0};
    c2_with_s2 = R / (4.0 * J);
    scale = std::fabs(f.v0 * S) + std::fabs(a0 * a0_j * a0_j) + std::fabs(f.distance) +
            std::fabs(with_s1.c0);
  }
  [[nodiscard]] Quadratic of(const ScalingBranch& b) const noexcept {
    return {common.c2 + b.s1 * with_s1.c2 + b.s2 * c2_with_s2, common.c1 + b.s1 * with_s1.c1,
            common.c0 + b.s1 * with_s1.c0, scale};
  }
};

// The root ar of a branch (p: its end position) that gives a valid profile (limits, stage
// lengths), if any: its pieces are appended to `out` in the axis' frame (direction `sign`).
bool solve_scaled_branch(const Frame& f, const AlStages& st, const ScalingBranch& b,
                         const Quadratic& p, double sign, Pieces& out, double& vr_out) noexcept {
  if (!(b.hi >= b.lo)) return false;
  double roots[2];
  int n_roots = 0;
  if (std::fabs(p.c2) * (std::fabs(b.lo) + std::fabs(b.hi)) <= 1e-14 * std::fabs(p.c1)) {
    if (p.c1 == 0.0) return false;
    roots[n_roots++] = -p.c0 / p.c1;
  } else {
    const double disc = p.c1 * p.c1 - 4.0 * p.c2 * p.c0;
    if (disc < 0.0) return false;
    const double q = -0.5 * (p.c1 + std::copysign(std::sqrt(disc), p.c1));
    roots[n_roots++] = q / p.c2;
    if (q != 0.0) roots[n_roots++] = p.c0 / q;
  }
  const double J = f.J, a0 = f.a0;
  const double eps = 1e-12;
  const double a_tol = eps * (1.0 + f.A);
  for (int i = 0; i < n_roots; ++i) {
    if (!(roots[i] >= b.lo - a_tol && roots[i] <= b.hi + a_tol)) continue;
    const double ar = std::clamp(roots[i], b.lo, b.hi);
    const double t1 = b.s1 * (ar - a0) / J, t2 = b.s2 * ar / J;
    if (t1 > st.ta * (1 + eps) || t2 > st.tv * (1 + eps)) continue;
    const double vr = scaled_cruise_velocity(f, st, b, ar);
    const double dr = -vr / st.td;
    if (vr < 0.0 || vr > f.V * (1 + eps) || -dr > std::min(f.D, J * st.tjd) * (1 + eps)) {
      continue;
    }
    // The end position misses the target by the rounding of P(ar) (a few ulps of its largest
    // term) and by the integration of the pieces (an acceleration residue of a few ulps of
    // |a0| or A held for up to T). When a bound on both is far below the tolerance, as in the
    // common case, the profile is accepted as is; otherwise (long, tiny moves) it is integrated
    // and checked, and the fallback takes over when it misses.
    const double duration = st.ta + st.tv + st.td + st.tjd;
    const double accuracy = 1e-9 * std::max(1.0, std::fabs(f.distance));
    const double risk =
        1e-15 * (p.magnitude(ar) + (std::fabs(a0) + f.A) * duration * duration + f.V * duration);
    if (risk > 1e-3 * accuracy) {
      Pieces body;
      build_scaled(f, st, b, ar, dr, 1.0, body);
      const Motion end = run(body, {0.0, f.v0, a0});
      if (std::fabs(end.p - f.distance) > accuracy || std::fabs(end.v) > 1e-9 * f.V) continue;
    }
    build_scaled(f, st, b, ar, dr, sign, out);
    vr_out = vr;
    return true;
  }
  return false;
}

// The thesis' time-fixed profile (Sec. 4.4, eqs. 4.24-4.29): the stages of the optimum's AL
// profile are scaled by alpha (eq. 4.24); the first stage keeps the jerk at j_max, the
// deceleration stage keeps its filter length Tjd (Fig. 4.16); the reached acceleration ar and
// deceleration dr then follow from closing the velocity (dr linear in vr) and the position (a
// quadratic in ar, eq. 4.29). For a moving start, ar may have to fall below a0 or below 0:
// besides the thesis' branch (ar >= a0, ar >= 0) those are tried too. Appends the profile to
// `out` (in the axis' frame). False when no root gives a valid profile; the caller then lowers
// vr instead.
bool thesis_time_scaling(const TimeFixedPlan& plan, double duration, Pieces& out,
                         double& vr_out) noexcept {
  if (!plan.scalable || !(duration > plan.t_low)) return false;
  AlStages st;
  if (!scale_stages(plan, duration, st)) return false;
  const Frame& f = plan.frame;
  const double a0 = f.a0, A = f.A;
  const double low = std::min(a0, 0.0), high = std::max(a0, 0.0);
  const ScalingBranch branches[3] = {
      {1.0, 1.0, high, A},                                        // the thesis' profile
      {a0 > 0.0 ? -1.0 : 1.0, a0 > 0.0 ? 1.0 : -1.0, low, high},  // ar between 0 and a0
      {-1.0, -1.0, -A, low},                                      // ar < a0, ar < 0
  };
  // The end position is continuous in ar across the branches: the branch over which it crosses
  // the target holds a root and is tried first (one quadratic solve in the common case).
  const ScaledEndPosition end_position(f, st);
  Quadratic p[3];
  bool crossing[3];
  for (int k = 0; k < 3; ++k) {
    p[k] = end_position.of(branches[k]);
    const double at_lo = p[k].at(branches[k].lo), at_hi = p[k].at(branches[k].hi);
    crossing[k] = (at_lo <= 0.0 && at_hi >= 0.0) || (at_lo >= 0.0 && at_hi <= 0.0);
  }
  for (const bool first_pass : {true, false}) {
    for (int k = 0; k < 3; ++k) {
      if (crossing[k] == first_pass &&
          solve_scaled_branch(f, st, branches[k], p[k], plan.s, out, vr_out)) {
        return true;
      }
    }
  }
  return false;
}

// Shortest feasible stretched duration >= at_least (after the recovery stage).
double earliest_stretch(TimeFixedPlan& plan, double at_least) noexcept {
  if (plan.upper && at_least >= plan.t_low && at_least <= upper_region_end(plan)) return at_least;
  if (plan.upper && at_least < plan.t_low) return plan.t_low;
  plan_lower_region(plan);
  return std::max(at_least, plan.t_b);
}

// The fallback's velocity when both stages saturate (first stage at +-A, braking at D), for a
// first stage that rises (sigma = 1, v >= the natural velocity) or brakes (sigma = -1): then
// duration * v is a quadratic in v. In the first stage's own frame (u = sigma v), its time is
// tau0 + (u - u0)/A and its displacement u^2/(2A) + u A/(2J) + gamma; the braking takes
// v/D + D/J and covers v^2/(2D) + v D/(2J). Returns the smallest root consistent with sigma,
// or 0 when there is none (a first guess only: the saturations are not checked).
double saturated_stretch_velocity(const Frame& f, double sigma, double duration) noexcept {
  const double u0 = sigma * f.v0, b0 = sigma * f.a0;
  const double tau0 = (f.A - b0) / f.J + b0 * b0 / (2.0 * f.J * f.A);
  Frame flipped = f;
  flipped.v0 = u0;
  flipped.a0 = b0;
  const double gamma = saturated_first_stage_offset(flipped);
  const double k2 = sigma / (2.0 * f.A) + 1.0 / (2.0 * f.D);
  const double k1 = tau0 - u0 / f.A + (f.D - f.A) / (2.0 * f.J) - duration;
  const double k0 = f.distance - sigma * gamma;
  const double vn = natural_velocity(f.v0, f.a0, f.J);
  const auto consistent = [&](double v) { return v > 0.0 && (sigma > 0.0) == (v >= vn); };
  if (std::fabs(k2) * f.V <= 1e-12 * std::fabs(k1)) {  // A == D for a braking first stage
    const double v = -k0 / k1;
    return consistent(v) ? v : 0.0;
  }
  const double disc = k1 * k1 - 4.0 * k2 * k0;
  if (disc < 0.0) return 0.0;
  const double q = -0.5 * (k1 + std::copysign(std::sqrt(disc), k1));
  const double r1 = q / k2, r2 = q != 0.0 ? k0 / q : 0.0;
  const double lo = std::min(r1, r2), hi = std::max(r1, r2);
  return consistent(lo) ? lo : consistent(hi) ? hi : 0.0;
}

// The fallback's common case in few steps: Newton-Raphson on h(v) = v (duration - t_first(v) -
// t_brake(v)) - (distance - d_first(v) - d_brake(v)), which is exactly the quadratic above when
// both stages saturate (and close to it otherwise), started from that quadratic's root. No
// bracket: false when it does not converge to a valid velocity (cruise not negative, within
// v_max); the caller then uses the bracketed solve.
bool solve_stretch_direct(const TimeFixedPlan& plan, double duration, double& v_out) noexcept {
  const Frame& f = plan.frame;
  double v = saturated_stretch_velocity(f, -1.0, duration);
  if (!(v > 0.0)) v = saturated_stretch_velocity(f, 1.0, duration);
  if (!(v > 0.0)) return false;
  bool converged = false;
  for (int iteration = 0; iteration < 8 && !converged; ++iteration) {
    const detail::StageMetrics first = detail::first_stage_metrics(f.v0, f.a0, v, f.J, f.A);
    const detail::StageMetrics brake = detail::braking_metrics(v, f.J, f.D);
    const double spare = duration - first.time - brake.time;
    const double h = v * spare - (f.distance - first.displacement - brake.displacement);
    const double rate = spare - v * (first.time_rate + brake.time_rate) + first.displacement_rate +
                        brake.displacement_rate;
    const double step = h / rate;
    if (!std::isfinite(step)) return false;
    v -= step;
    if (!(v > 0.0 && v <= f.V)) return false;
    converged = std::fabs(step) <= 1e-14 * v;
  }
  if (!converged) return false;
  const double error = stretched_duration(f, v, nullptr) - duration;
  if (!(std::fabs(error) <= 1e-12 * duration) ||
      cruise_room(f, v) < -position_tolerance(f)) {
    return false;
  }
  v_out = v;
  return true;
}

// Cruise velocity whose stretched duration is `duration` (a feasible one).
bool solve_stretch(TimeFixedPlan& plan, double duration, double& v_out) noexcept {
  const Frame& f = plan.frame;
  const bool in_upper = plan.upper && duration <= upper_region_end(plan);
  // Common case: both stages saturated: duration * v is a quadratic in v.
  if (in_upper) {
    const double gamma = saturated_first_stage_offset(f);
    const double v1 = f.v0 + (f.A * f.A - f.a0 * f.a0) / (2.0 * f.J);
    const double e0 = (f.A - f.a0) / f.J + f.A / f.J - (f.A * f.A / (2.0 * f.J) + v1) / f.A;
    const double k2 = 1.0 / (2.0 * f.A) + 1.0 / (2.0 * f.D);
    const double k1 = e0 + f.D / f.J - (f.A + f.D) / (2.0 * f.J) - duration;
    const double k0 = f.distance - gamma;
    const double disc = k1 * k1 - 4.0 * k2 * k0;
    if (disc >= 0.0) {
      const double q = -0.5 * (k1 + std::copysign(std::sqrt(disc), k1));
      for (double v : {q / k2, k0 / q}) {
        if (v >= plan.v_mid && v <= plan.v_top * (1.0 + 1e-12) && both_stages_saturate(f, v) &&
            std::fabs(stretched_duration(f, v, nullptr) - duration) <= 1e-9 * duration) {
          v_out = std::min(v, plan.v_top);
          return true;
        }
      }
    }
  }
  auto g = [&](double v) { return stretched_duration(f, v, nullptr) - duration; };
  if (!in_upper) plan_lower_region(plan);
  if (!in_upper && plan.hold_at_stop) {  // the full stop, then a hold
    v_out = 0.0;
    return duration >= plan.t_b;
  }
  double v_high = in_upper ? plan.v_top : plan.v_b;
  double v_low = in_upper ? plan.v_mid : 0.0;
  if (!(v_high > 0.0)) return false;
  const double g_high = g(v_high);
  if (g_high > 0.0) return false;
  double g_low = v_low > 0.0 ? g(v_low) : -1.0;
  if (g_low <= 0.0) {
    // Cruising the whole distance at distance/duration is too slow from rest (and usually from
    // a moving start): the first guess for the low end; halve until the bracket holds.
    v_low = std::min(v_high, std::fabs(f.distance) / duration);
    if (!(v_low > 0.0)) v_low = v_high;
    g_low = g(v_low);
    for (int k = 0; k < 80 && g_low <= 0.0; ++k) {
      v_low *= 0.5;
      g_low = g(v_low);
    }
  }
  if (g_low <= 0.0) return false;
  // Newton on the duration: d/dv [t_first + t_brake + (distance - d(v)) / v].
  auto g_dg = [&](double v, double& rate) {
    const detail::StageMetrics first = detail::first_stage_metrics(f.v0, f.a0, v, f.J, f.A);
    const detail::StageMetrics brake = detail::braking_metrics(v, f.J, f.D);
    const double room = f.distance - first.displacement - brake.displacement;
    rate = first.time_rate + brake.time_rate -
           (first.displacement_rate + brake.displacement_rate) / v - room / (v * v);
    return first.time + brake.time + room / v - duration;
  };
  v_out = detail::solve_newton(g_dg, v_low, v_high, g_low, g_high, 1e-13 * duration);
  // The cruise must not be negative.
  return cruise_room(f, v_out) >= -position_tolerance(f);
}

}  // namespace

double stop_position(const State& state, const Limits& limits) noexcept {
  const Frame f = make_frame(1, {state.p, state.v, state.a}, state.p, limits);
  return state.p + f1_displacement(f, 0.0);
}

Status generate_time_optimal(const State& start, double target, const Limits& limits,
                             Trajectory& out) noexcept {
  if (Status s = validate(start, target, limits); !s.ok()) return s;
  Pieces pieces;
  ProfileInfo info;
  OptimumDetails details;
  if (!solve_time_optimal(start, target, limits, pieces, info, details)) {
    return {Result::NoSolution, "target", target};
  }
  if (Status s = duration_status(pieces.total_time()); !s.ok()) return s;
  if (Status s = capacity_status(pieces); !s.ok()) return s;
  emit(start, target, pieces, info, out);
  return {};
}

Status generate_full_stop(const State& start, const Limits& limits, Trajectory& out) noexcept {
  if (Status s = validate(start, start.p, limits); !s.ok()) return s;
  Pieces pieces;
  const double J = limits.j_max, D = limits.d_max;
  if (std::fabs(start.a) > D) pieces.add((std::fabs(start.a) - D) / J, start.a > 0.0 ? -J : J);
  const Motion m = run(pieces, {start.p, start.v, start.a});
  first_stage(m.v, m.a, 0.0, J, D, pieces);
  const Motion end = run(pieces, {start.p, start.v, start.a});
  ProfileInfo info;
  info.type = pieces.count ? ProfileType::FullStop : ProfileType::AtRest;
  if (Status s = capacity_status(pieces); !s.ok()) return s;
  emit(start, end.p, pieces, info, out);
  return {};
}

namespace {

// Everything a time-fixed or synchronized calculation needs of one axis, computed once; the
// stretch (time-fixed) plan only when a longer duration is asked for.
struct AxisPlan {
  Pieces optimal;  // time-optimal pieces, recovery included
  ProfileInfo info;
  OptimumDetails details;
  double t_optimal = 0.0;
  bool stretch_ready = false;  // plan_time_fixed done
  bool stretchable = false;    // a family-1 stretch exists
  TimeFixedPlan stretch;
};

Status plan_axis(const State& start, double target, const Limits& limits, AxisPlan& plan) noexcept {
  if (Status s = validate(start, target, limits); !s.ok()) return s;
  if (!solve_time_optimal(start, target, limits, plan.optimal, plan.info, plan.details)) {
    return {Result::NoSolution, "target", target};
  }
  plan.t_optimal = plan.optimal.total_time();
  return duration_status(plan.t_optimal);
}

// The axis' stretch plan (Sec. 4.4), or null when the axis cannot be stretched.
TimeFixedPlan* stretch_plan(AxisPlan& plan, double target, const Limits& limits) noexcept {
  if (!plan.stretch_ready) {
    plan.stretch_ready = true;
    plan.stretchable = plan.info.type != ProfileType::AtRest &&
                       plan_time_fixed(plan.details.after_recovery, target, limits, plan.info,
                                       plan.t_optimal - plan.info.recovery_s,
                                       plan.details.stop_displacement, plan.stretch);
    plan.stretch.optimum_stages = plan.details.stages;
  }
  return plan.stretchable ? &plan.stretch : nullptr;
}

// In the frame of a stretch: the full stop (first stage to rest), a hold, then the time-optimal
// move from rest over what remains to the target; exactly `duration` seconds. False when that
// does not fit (the duration, or `max_pieces`: the storage left beside the recovery stage).
bool stop_hold_move(const Frame& f, double duration, int max_pieces, Pieces& body) noexcept;

bool stop_hold_move(const Frame& f, double duration, int max_pieces, Pieces& body) noexcept {
  const detail::StageMetrics stop = detail::first_stage_metrics(f.v0, f.a0, 0.0, f.J, f.A);
  const double room = cruise_room(f, 0.0);
  if (!(room >= -position_tolerance(f))) return false;
  Candidate move;
  move.pieces.count = 0;
  move.time = 0.0;
  if (room > position_tolerance(f)) {
    Frame rest = f;
    rest.v0 = 0.0;
    rest.a0 = 0.0;
    rest.distance = room;
    rest.tolerance = 1e-15 * room + 1e-300;
    if (!family1(rest, 1, move)) return false;
  }
  const double hold = duration - stop.time - move.time;
  if (!(hold >= 0.0)) return false;
  body.count = 0;
  stop.append_to(body);
  body.add(hold, 0.0);
  if (body.count + move.pieces.count > max_pieces) return false;
  body.append(move.pieces);
  return true;
}

// The axis reaches its target before `duration` and holds it: the slowest profile of the
// lowered-vr family that ends by then (the end of its upper region, cruise at the natural
// velocity v_mid; ProfileType::TimeFixed), else the time-optimal profile (its type kept), then a
// hold at rest on the target (info.hold_s). Used for
// the durations no hold-free profile of the families above meets (a moving start whose target is
// too close to stretch the motion without reversing): being at rest on the target at some
// instant, an axis can be at rest there at any later one, so every duration from the optimum on
// is feasible and the synchronization never has to wait beyond the slowest axis' optimum.
void arrive_and_hold(AxisPlan& plan, double target, const Limits& limits, double duration,
                     Pieces& pieces, ProfileInfo& info) noexcept {
  const double recovery = plan.info.recovery_s;
  TimeFixedPlan* stretch = stretch_plan(plan, target, limits);
  Pieces body;
  double v = 0.0;
  if (stretch && stretch->upper && stretch->v_mid > 0.0 &&
      recovery + upper_region_end(*stretch) <= duration &&
      cruise_room(stretch->frame, stretch->v_mid) >= 0.0) {
    (void)stretched_duration(stretch->frame, stretch->v_mid, &body);
    v = stretch->v_mid;
  }
  if (body.count > 0 && plan.details.recovery_count + body.count + 1 <=
                            static_cast<int>(Trajectory::kMaxSegments)) {
    pieces.count = 0;
    for (int i = 0; i < plan.details.recovery_count; ++i) {
      pieces.add(plan.optimal.duration[i], plan.optimal.jerk[i]);
    }
    pieces.append(body, stretch->s);
    info = {};
    info.type = ProfileType::TimeFixed;
    info.direction = stretch->s;
    info.cruise_velocity = stretch->s * v;
    info.recovery_s = recovery;
  } else {
    pieces = plan.optimal;  // (its description kept: the profile is the optimum's)
    info = plan.info;
  }
  info.stage_scaling = false;
  info.hold_s = std::max(duration - pieces.total_time(), 0.0);
  pieces.add(info.hold_s, 0.0);
}

// Pieces and description of a planned axis that lasts exactly `duration` seconds: the optimum
// itself, the thesis' stage scaling, the fallback that lowers vr, or (where none of them fits)
// the arrival before the end and a hold.
Status stretch_axis(AxisPlan& plan, double target, const Limits& limits, double duration,
                    Pieces& pieces, ProfileInfo& info) noexcept {
  const double tol = 1e-12 * std::max(1.0, plan.t_optimal);
  if (!std::isfinite(duration) || duration < plan.t_optimal - tol || duration > kMaxDuration) {
    return {Result::InvalidDuration, "duration", duration};
  }
  if (duration <= plan.t_optimal + tol) {
    pieces = plan.optimal;
    info = plan.info;
    return {};
  }
  const double recovery = plan.info.recovery_s;
  const int room_for_body =
      static_cast<int>(Trajectory::kMaxSegments) - plan.details.recovery_count;
  // The recovery stage is the same as the optimum's.
  pieces.count = 0;
  for (int i = 0; i < plan.details.recovery_count; ++i) {
    pieces.add(plan.optimal.duration[i], plan.optimal.jerk[i]);
  }
  info = {};
  if (plan.info.type == ProfileType::AtRest) {
    pieces.add(duration - recovery, 0.0);
    info.type = ProfileType::AtRest;
  } else {
    TimeFixedPlan* stretch = stretch_plan(plan, target, limits);
    if (!stretch) {
      arrive_and_hold(plan, target, limits, duration, pieces, info);
      return {};
    }
    double v = 0.0;
    info.stage_scaling = thesis_time_scaling(*stretch, duration - recovery, pieces, v);
    if (!info.stage_scaling) {
      // Fallback: keep j_max in every stage and lower the cruise velocity instead (the direct
      // Newton solve first; the bracketed one, which also knows the infeasible durations, when
      // that one does not converge).
      Pieces body;
      if (!solve_stretch_direct(*stretch, duration - recovery, v) &&
          (earliest_stretch(*stretch, duration - recovery) > duration - recovery + tol ||
           !solve_stretch(*stretch, duration - recovery, v))) {
        // (no lowered vr fits: the target is just beyond the full-stop position)
        if (!stop_hold_move(stretch->frame, duration - recovery, room_for_body, body)) {
          arrive_and_hold(plan, target, limits, duration, pieces, info);
          return {};
        }
        v = -1.0;
      }
      if (v < 0.0) {
        v = 0.0;  // body made above
      } else if (v > 0.0) {
        (void)stretched_duration(stretch->frame, v, &body);
      } else {  // the target is the full-stop position: stop, then hold
        const Frame& f = stretch->frame;
        const detail::StageMetrics stop = detail::first_stage_metrics(f.v0, f.a0, 0.0, f.J, f.A);
        stop.append_to(body);
        body.add(duration - recovery - stop.time, 0.0);
      }
      // A cruise at a tiny velocity over a tiny room (a target just beyond the full-stop
      // position) lasts room / v, which rounding spoils (an ulp of the distance over v): beyond
      // 1e-10 of the duration, the full stop, a hold and the short move from rest instead.
      if (std::fabs(body.total_time() - (duration - recovery)) > 1e-10 * std::max(1.0, duration)) {
        if (!stop_hold_move(stretch->frame, duration - recovery, room_for_body, body)) {
          arrive_and_hold(plan, target, limits, duration, pieces, info);
          return {};
        }
        v = 0.0;
      }
      pieces.append(body, stretch->s);
    }
    info.type = ProfileType::TimeFixed;
    info.direction = stretch->s;
    info.cruise_velocity = stretch->s * v;
  }
  info.recovery_s = recovery;
  return {};
}

}  // namespace

double earliest_feasible_duration(const State& start, double target, const Limits& limits,
                                  double at_least) noexcept {
  AxisPlan plan;
  if (!plan_axis(start, target, limits, plan).ok() || !std::isfinite(at_least)) return -1.0;
  // Every duration from the optimum on is feasible (arrive_and_hold).
  return std::max(at_least, plan.t_optimal);
}

Status generate_time_fixed(const State& start, double target, const Limits& limits,
                           double duration, Trajectory& out) noexcept {
  AxisPlan plan;
  if (Status s = plan_axis(start, target, limits, plan); !s.ok()) return s;
  Pieces pieces;
  ProfileInfo info;
  if (Status s = stretch_axis(plan, target, limits, duration, pieces, info); !s.ok()) return s;
  if (Status s = capacity_status(pieces); !s.ok()) return s;
  emit(start, target, pieces, info, out);
  return {};
}

const char* to_string(SyncMode mode) noexcept {
  switch (mode) {
    case SyncMode::Time: return "time";
    case SyncMode::Phase: return "phase";
    case SyncMode::TimeFallback: return "time-fallback";
  }
  return "?";
}

namespace {

Status validate_time_step(double time_step) noexcept {
  if (!std::isfinite(time_step)) return {Result::NotFinite, "time_step", time_step};
  if (time_step != 0.0 && !(time_step >= kMinLimit && time_step <= kMaxDuration)) {
    return {Result::OutOfRange, "time_step", time_step};
  }
  return {};
}

// The smallest multiple k * time_step [s] not shorter than `duration` (a multiple within the
// generators' tolerance, 1e-12 relative, below it counts: it is met by the optimum itself).
double discrete_duration(double duration, double time_step) noexcept {
  if (!(time_step > 0.0)) return duration;
  double k = std::ceil(duration / time_step);
  const double tol = 1e-12 * std::max(1.0, duration);
  if (k >= 1.0 && (k - 1.0) * time_step >= duration - tol) k -= 1.0;
  if (k * time_step < duration - tol) k += 1.0;
  return std::max(k, 1.0) * time_step;
}

// Where a trajectory leaves a position range: "" when it stays inside (to 1e-12 of the range's
// magnitude), else the limit's name ("q_min" / "q_max") and in `reached` the extreme position.
const char* range_exceeded(const Trajectory& t, const PositionRange& range,
                           double& reached) noexcept {
  double lowest = 0.0, highest = 0.0;
  t.position_extremes(lowest, highest);
  const double tol = 1e-12 * std::max({1.0, std::fabs(range.q_min), std::fabs(range.q_max)});
  if (lowest < range.q_min - tol) {
    reached = lowest;
    return "q_min";
  }
  if (highest > range.q_max + tol) {
    reached = highest;
    return "q_max";
  }
  return "";
}

// The full stop from `start` braking at most at `limit` (an |a| above it first ramped back).
void stop_pieces(const State& start, const Limits& l, double limit, Pieces& out) noexcept {
  out.count = 0;
  out.overflowed = false;
  const double J = l.j_max;
  if (std::fabs(start.a) > limit) out.add((std::fabs(start.a) - limit) / J, start.a > 0.0 ? -J : J);
  const Motion m = run(out, {start.p, start.v, start.a});
  first_stage(m.v, m.a, 0.0, J, limit, out);
}

// An axis that must stop before it moves (its profile would leave its range): the stop, and
// the plan of the move from rest where it ends.
struct StopFirst {
  Pieces stop;
  double stop_s = 0.0;
  State rest{};
};

// The stop of a StopFirst: braking at min(a_max, d_max) (within both bounds of the contract of
// types.hpp), or at d_max when that one stays inside the range and the other does not.
// False when no stop stays inside: `full_stop` then holds the stop that goes least far.
bool plan_stop_first(const State& start, const Limits& l, const PositionRange& range,
                     StopFirst& plan, Trajectory& full_stop, const char*& field,
                     double& reached) noexcept {
  const double limits_to_try[2] = {std::min(l.a_max, l.d_max), l.d_max};
  for (int k = 0; k < (l.d_max > l.a_max ? 2 : 1); ++k) {
    stop_pieces(start, l, limits_to_try[k], plan.stop);
    const Motion end = run(plan.stop, {start.p, start.v, start.a});
    emit(start, end.p, plan.stop, ProfileInfo{.type = ProfileType::FullStop}, full_stop);
    field = range_exceeded(full_stop, range, reached);
    if (*field == '\0') {
      plan.stop_s = plan.stop.total_time();
      plan.rest = {end.p, 0.0, 0.0};
      return true;
    }
  }
  return false;
}

// The stop, then the move from rest (time-optimal when duration <= 0, else stretched so that
// the whole lasts `duration`).
Status stop_then_move(const StopFirst& plan, double target, const Limits& l, double duration,
                      Pieces& pieces, ProfileInfo& info) noexcept {
  AxisPlan move;
  if (Status s = plan_axis(plan.rest, target, l, move); !s.ok()) return s;
  Pieces body;
  if (duration > 0.0) {
    if (Status s = stretch_axis(move, target, l, duration - plan.stop_s, body, info); !s.ok()) {
      return s;
    }
  } else {
    body = move.optimal;
    info = move.info;
  }
  pieces = plan.stop;
  pieces.append(body);
  info.recovery_s = 0.0;
  return {};
}

// Phase synchronization (SyncOptions::phase): true when it applies, with every axis' trajectory
// written; false (nothing written) when the states are not collinear with the move or the
// reference problem cannot be posed (limits out of the accepted range once brought onto it).
bool phase_synchronize(std::span<const State> starts, std::span<const double> targets,
                       std::span<const Limits> limits, double time_step,
                       std::span<Trajectory> out, double& duration) noexcept {
  const std::size_t n = starts.size();
  std::size_t ref = 0;
  double v_scale = 0.0, a_scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::fabs(targets[i] - starts[i].p) > std::fabs(targets[ref] - starts[ref].p)) ref = i;
    v_scale = std::max(v_scale, std::fabs(starts[i].v));
    a_scale = std::max(a_scale, std::fabs(starts[i].a));
  }
  const double d_ref = targets[ref] - starts[ref].p;
  if (!(d_ref != 0.0)) return false;
  const double lambda = starts[ref].v / d_ref, mu = starts[ref].a / d_ref;
  Limits l = limits[ref];
  std::array<double, kMaxAxes> ratio{};
  for (std::size_t i = 0; i < n; ++i) {
    const double d = targets[i] - starts[i].p;
    if (std::fabs(starts[i].v - lambda * d) > 1e-12 * v_scale ||
        std::fabs(starts[i].a - mu * d) > 1e-12 * a_scale) {
      return false;
    }
    ratio[i] = d / d_ref;  // |ratio| <= 1
    if (ratio[i] == 0.0) continue;
    const double c = std::fabs(ratio[i]);
    l.v_max = std::min(l.v_max, limits[i].v_max / c);
    l.a_max = std::min(l.a_max, limits[i].a_max / c);
    l.d_max = std::min(l.d_max, limits[i].d_max / c);
    l.j_max = std::min(l.j_max, limits[i].j_max / c);
  }
  Trajectory path;
  const Status s = generate_time_optimal(starts[ref], targets[ref], l, time_step, path);
  if (!s.ok()) return false;
  std::array<double, Trajectory::kMaxSegments> durations{}, jerks{};
  const std::size_t count = path.segment_count();
  for (std::size_t k = 0; k < count; ++k) durations[k] = path.segment(k).duration;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < count; ++k) jerks[k] = ratio[i] * path.segment(k).j;
    ProfileInfo info = path.info();
    const double c = ratio[i];
    info.direction = c > 0.0 ? info.direction : c < 0.0 ? -info.direction : 0;
    info.peak_acceleration *= c;
    info.cruise_velocity *= c;
    info.peak_deceleration *= c;
    if (c == 0.0) info.type = ProfileType::AtRest;
    (void)out[i].assign(starts[i], std::span(durations).first(count),
                        std::span(jerks).first(count), targets[i], info);
  }
  duration = path.duration();
  return true;
}

}  // namespace

Status generate_time_optimal(const State& start, double target, const Limits& limits,
                             double time_step, Trajectory& out) noexcept {
  if (Status s = validate_time_step(time_step); !s.ok()) return s;
  if (!(time_step > 0.0)) return generate_time_optimal(start, target, limits, out);
  AxisPlan plan;
  if (Status s = plan_axis(start, target, limits, plan); !s.ok()) return s;
  const double duration = discrete_duration(plan.t_optimal, time_step);
  if (Status s = duration_status(duration); !s.ok()) return s;
  Pieces pieces;
  ProfileInfo info;
  if (Status s = stretch_axis(plan, target, limits, duration, pieces, info); !s.ok()) return s;
  if (Status s = capacity_status(pieces); !s.ok()) return s;
  emit(start, target, pieces, info, out);
  return {};
}

Status generate_time_optimal(const State& start, double target, const Limits& limits,
                             const PositionRange& range, Trajectory& out) noexcept {
  const std::span<const PositionRange> ranges(&range, 1);
  SyncResult result;
  Status s = generate_synchronized(std::span(&start, 1), std::span(&target, 1),
                                   std::span(&limits, 1), SyncOptions{.ranges = ranges},
                                   std::span(&out, 1), result);
  s.axis = -1;  // a single-axis problem
  return s;
}

Status generate_synchronized(std::span<const State> starts, std::span<const double> targets,
                             std::span<const Limits> limits, std::span<Trajectory> out,
                             double& duration) noexcept {
  SyncResult result;
  const Status s = generate_synchronized(starts, targets, limits, SyncOptions{}, out, result);
  if (s.ok()) duration = result.duration;
  return s;
}

namespace {

// generate_synchronized with phase synchronization or position ranges, after every axis is
// planned (`common`: the slowest optimum). Its scratch storage (16 trajectories and stop plans)
// is kept out of the plain case's stack frame.
[[gnu::noinline]] Status synchronize_extended(std::span<const State> starts,
                                              std::span<const double> targets,
                                              std::span<const Limits> limits,
                                              const SyncOptions& options,
                                              std::array<AxisPlan, kMaxAxes>& plans, double common,
                                              std::span<Trajectory> out,
                                              SyncResult& result) noexcept {
  const std::size_t n = starts.size();
  const bool ranged = !options.ranges.empty();
  // Scratch trajectories (the output is written only on success, or with the full stops).
  struct Scratch {
    std::array<Trajectory, kMaxAxes> trajectories;
    std::array<StopFirst, kMaxAxes> stop_first;
  } scratch;
  Scratch* extra = &scratch;

  const auto leaves_range = [&](std::size_t i, const Trajectory& t) {
    double reached = 0.0;
    return ranged && *range_exceeded(t, options.ranges[i], reached) != '\0';
  };
  if (options.phase) {
    double phase_duration = 0.0;
    bool inside = phase_synchronize(starts, targets, limits, options.time_step,
                                    std::span(extra->trajectories).first(n), phase_duration);
    for (std::size_t i = 0; inside && i < n; ++i) inside = !leaves_range(i, extra->trajectories[i]);
    if (inside) {
      for (std::size_t i = 0; i < n; ++i) out[i] = extra->trajectories[i];
      result = {phase_duration, SyncMode::Phase};
      return {};
    }
  }
  // The slowest axis sets the duration (eq. 4.23), rounded up to the time step; every axis can
  // meet it (stretch_axis). With position ranges, an axis whose profile leaves its range stops
  // first, then moves from rest (StopFirst); when that takes longer, the duration grows and the
  // axes are solved again (at most once more per axis).
  std::array<Pieces, kMaxAxes> pieces;
  std::array<ProfileInfo, kMaxAxes> infos;
  std::array<bool, kMaxAxes> stops{};
  common = discrete_duration(common, options.time_step);
  for (std::size_t pass = 0;; ++pass) {
    if (Status s = duration_status(common); !s.ok()) return s;
    bool grown = false;
    for (std::size_t i = 0; i < n;) {
      Status s = stops[i]
                     ? stop_then_move(extra->stop_first[i], targets[i], limits[i], common,
                                      pieces[i], infos[i])
                     : stretch_axis(plans[i], targets[i], limits[i], common, pieces[i], infos[i]);
      if (s.ok()) s = capacity_status(pieces[i]);
      if (!s.ok()) {
        s.axis = static_cast<int>(i);
        return s;
      }
      if (ranged) emit(starts[i], targets[i], pieces[i], infos[i], extra->trajectories[i]);
      if (!ranged || !leaves_range(i, extra->trajectories[i])) {
        ++i;
        continue;
      }
      const char* field = "";
      double reached = 0.0;
      if (stops[i] || pass > n ||
          !plan_stop_first(starts[i], limits[i], options.ranges[i], extra->stop_first[i],
                           extra->trajectories[i], field, reached)) {
        if (stops[i] || pass > n)
          return {Result::NoSolution, "q_max", reached, static_cast<int>(i)};
        // No stop stays inside: every axis stops (the full stop, the one that goes least far).
        result = {0.0, SyncMode::Time};
        for (std::size_t k = 0; k < n; ++k) {
          if (Status stop = generate_full_stop(starts[k], limits[k], out[k]); !stop.ok()) {
            stop.axis = static_cast<int>(k);  // (validated above: not expected)
            return stop;
          }
          result.duration = std::max(result.duration, out[k].duration());
        }
        return {Result::PositionLimit, field, reached, static_cast<int>(i)};
      }
      stops[i] = true;
      Pieces fastest;
      ProfileInfo info;
      if (Status m =
              stop_then_move(extra->stop_first[i], targets[i], limits[i], 0.0, fastest, info);
          !m.ok()) {
        m.axis = static_cast<int>(i);
        return m;
      }
      const double needed = discrete_duration(fastest.total_time(), options.time_step);
      if (needed > common) {
        common = needed;
        grown = true;
      }
      // (the same axis is solved again, now stopping first)
    }
    if (!grown) break;
  }
  for (std::size_t i = 0; i < n; ++i) emit(starts[i], targets[i], pieces[i], infos[i], out[i]);
  result = {common, options.phase ? SyncMode::TimeFallback : SyncMode::Time};
  return {};
}

}  // namespace

Status generate_synchronized(std::span<const State> starts, std::span<const double> targets,
                             std::span<const Limits> limits, const SyncOptions& options,
                             std::span<Trajectory> out, SyncResult& result) noexcept {
  const std::size_t n = starts.size();
  if (n > kMaxAxes) return {Result::CapacityExceeded, "axes", static_cast<double>(n)};
  if (targets.size() != n || limits.size() != n || out.size() != n ||
      (!options.ranges.empty() && options.ranges.size() != n)) {
    return {Result::CapacityExceeded, "axes (span sizes differ)", static_cast<double>(n)};
  }
  if (Status s = validate_time_step(options.time_step); !s.ok()) return s;
  const bool ranged = !options.ranges.empty();
  std::array<AxisPlan, kMaxAxes> plans;
  double common = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    Status s = plan_axis(starts[i], targets[i], limits[i], plans[i]);
    if (s.ok() && ranged) s = validate(options.ranges[i], targets[i]);
    if (!s.ok()) {
      s.axis = static_cast<int>(i);
      return s;
    }
    common = std::max(common, plans[i].t_optimal);
  }
  if (ranged || options.phase) {
    return synchronize_extended(starts, targets, limits, options, plans, common, out, result);
  }
  // The slowest axis sets the duration (eq. 4.23), rounded up to the time step; every axis can
  // meet it (stretch_axis).
  common = discrete_duration(common, options.time_step);
  if (Status s = duration_status(common); !s.ok()) return s;
  std::array<Pieces, kMaxAxes> pieces;
  std::array<ProfileInfo, kMaxAxes> infos;
  for (std::size_t i = 0; i < n; ++i) {
    Status s = stretch_axis(plans[i], targets[i], limits[i], common, pieces[i], infos[i]);
    if (s.ok()) s = capacity_status(pieces[i]);
    if (!s.ok()) {
      s.axis = static_cast<int>(i);
      return s;
    }
  }
  // Every axis solved: only now is the output written (it is left untouched on error).
  for (std::size_t i = 0; i < n; ++i) emit(starts[i], targets[i], pieces[i], infos[i], out[i]);
  result = {common, SyncMode::Time};
  return {};
}

}  // namespace mla::otg
