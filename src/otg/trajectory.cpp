#include "mla/otg/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace mla::otg {

const char* to_string(ProfileType type) noexcept {
  switch (type) {
    case ProfileType::AtRest: return "at-rest";
    case ProfileType::TypeI: return "I";
    case ProfileType::TypeII: return "II";
    case ProfileType::TypeIIIa: return "III-a";
    case ProfileType::TypeIIIb: return "III-b";
    case ProfileType::TypeIIIc: return "III-c";
    case ProfileType::TypeIVa: return "IV-a";
    case ProfileType::TypeIVb: return "IV-b";
    case ProfileType::TypeIVc: return "IV-c";
    case ProfileType::SignChange: return "sign-change";
    case ProfileType::FullStop: return "full-stop";
    case ProfileType::TimeFixed: return "time-fixed";
  }
  return "?";
}

void Trajectory::reset(const State& start) noexcept {
  count_ = 0;
  duration_ = 0.0;
  start_ = start;
  end_ = start;
  cursor_ = start;
  info_ = {};
}

namespace {

// State after a piece of `duration` seconds at jerk `jerk` from `from`. A ramp that brings the
// acceleration back to zero does so up to rounding; a residue of 1e-16 m/s^2 held through an
// hour-long cruise would shift the end by nanometres: it is snapped to zero.
State advance(const State& from, double duration, double jerk) noexcept {
  const Sample next = integrate(from.p, from.v, from.a, jerk, duration);
  const double rounding = 8.0 * 2.2e-16 * (std::fabs(from.a) + std::fabs(jerk * duration));
  return {next.p, next.v, std::fabs(next.a) <= rounding ? 0.0 : next.a};
}

}  // namespace

bool Trajectory::append(double duration, double jerk) noexcept {
  if (!(duration > 0.0)) return true;
  if (count_ == kMaxSegments) return false;
  segments_[count_++] = {duration_, duration, cursor_.p, cursor_.v, cursor_.a, jerk};
  cursor_ = advance(cursor_, duration, jerk);
  duration_ += duration;
  return true;
}

bool Trajectory::assign(const State& start, std::span<const double> durations,
                        std::span<const double> jerks, double target,
                        const ProfileInfo& info) noexcept {
  State cursor = start;
  double t = 0.0;
  std::size_t count = 0;
  bool fits = true;
  for (std::size_t i = 0; i < durations.size(); ++i) {
    const double duration = durations[i], jerk = jerks[i];
    if (!(duration > 0.0)) continue;
    if (count == kMaxSegments) {
      fits = false;
      break;
    }
    segments_[count++] = {t, duration, cursor.p, cursor.v, cursor.a, jerk};
    cursor = advance(cursor, duration, jerk);
    t += duration;
  }
  count_ = count;
  duration_ = t;
  start_ = start;
  cursor_ = cursor;
  finish(target, info);
  return fits;
}

void Trajectory::finish(double target, const ProfileInfo& info) noexcept {
  end_ = {target, 0.0, 0.0};
  info_ = info;
}

Sample Trajectory::at(double t) const noexcept {
  if (count_ == 0 || t <= 0.0) {
    const Segment* first = count_ ? &segments_[0] : nullptr;
    return {start_.p, start_.v, start_.a, first && t >= 0.0 ? first->j : 0.0};
  }
  if (t >= duration_) return {end_.p, end_.v, end_.a, 0.0};
  // Last segment whose start is <= t.
  std::size_t lo = 0, hi = count_;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (segments_[mid].t0 <= t ? lo : hi) = mid;
  }
  const Segment& s = segments_[lo];
  return integrate(s.p, s.v, s.a, s.j, t - s.t0);
}

double Trajectory::max_abs_velocity() const noexcept {
  double best = std::max(std::fabs(start_.v), std::fabs(end_.v));
  for (std::size_t i = 0; i < count_; ++i) {
    const Segment& s = segments_[i];
    const Sample e = integrate(s.p, s.v, s.a, s.j, s.duration);
    best = std::max(best, std::fabs(e.v));
    // Interior extremum where the acceleration crosses zero.
    if (s.j != 0.0) {
      const double tz = -s.a / s.j;
      if (tz > 0.0 && tz < s.duration) {
        best = std::max(best, std::fabs(s.v + tz * (s.a + tz * s.j / 2.0)));
      }
    }
  }
  return best;
}

void Trajectory::position_extremes(double& lowest, double& highest) const noexcept {
  lowest = std::min(start_.p, end_.p);
  highest = std::max(start_.p, end_.p);
  const auto note = [&](double p) {
    lowest = std::min(lowest, p);
    highest = std::max(highest, p);
  };
  for (std::size_t i = 0; i < count_; ++i) {
    const Segment& s = segments_[i];
    note(integrate(s.p, s.v, s.a, s.j, s.duration).p);
    // Interior extrema: v + a t + j t^2 / 2 = 0.
    double roots[2];
    int n = 0;
    if (s.j != 0.0) {
      const double disc = s.a * s.a - 2.0 * s.j * s.v;
      if (disc >= 0.0) {
        const double r = std::sqrt(disc);
        roots[n++] = (-s.a + r) / s.j;
        roots[n++] = (-s.a - r) / s.j;
      }
    } else if (s.a != 0.0) {
      roots[n++] = -s.v / s.a;
    }
    for (int k = 0; k < n; ++k) {
      if (roots[k] > 0.0 && roots[k] < s.duration) note(integrate(s.p, s.v, s.a, s.j, roots[k]).p);
    }
  }
}

double Trajectory::max_abs_acceleration() const noexcept {
  double best = std::fabs(start_.a);
  for (std::size_t i = 0; i < count_; ++i) {
    const Segment& s = segments_[i];
    best = std::max({best, std::fabs(s.a), std::fabs(s.a + s.j * s.duration)});
  }
  return best;
}

double Trajectory::max_abs_jerk() const noexcept {
  double best = 0.0;
  for (std::size_t i = 0; i < count_; ++i) best = std::max(best, std::fabs(segments_[i].j));
  return best;
}

Sample Sampler::at(double t) noexcept {
  const Trajectory& traj = *trajectory_;
  const std::size_t n = traj.segment_count();
  if (n == 0 || t <= 0.0 || t >= traj.duration()) return traj.at(t);
  if (index_ >= n || traj.segment(index_).t0 > t) index_ = 0;  // time went back: restart
  while (index_ + 1 < n && traj.segment(index_ + 1).t0 <= t) ++index_;
  const Segment& s = traj.segment(index_);
  return integrate(s.p, s.v, s.a, s.j, t - s.t0);
}

}  // namespace mla::otg
