#include "mla/otg/types.hpp"

#include <cmath>
#include <cstdio>

namespace mla::otg {
namespace {

Status check_value(const char* field, double value, bool is_limit) noexcept {
  if (!std::isfinite(value)) return {Result::NotFinite, field, value};
  if (is_limit && value <= 0.0) return {Result::NonPositiveLimit, field, value};
  if (std::fabs(value) > kMaxMagnitude || (is_limit && value < kMinLimit)) {
    return {Result::OutOfRange, field, value};
  }
  return {};
}

}  // namespace

Status validate(const Limits& limits) noexcept {
  // Fast path (every call of the generators): all limits in [kMinLimit, kMaxMagnitude], which
  // also rules out NaN and infinities (their comparisons are false).
  const auto in_range = [](double x) { return x >= kMinLimit && x <= kMaxMagnitude; };
  if (in_range(limits.v_max) && in_range(limits.a_max) && in_range(limits.d_max) &&
      in_range(limits.j_max)) {
    return {};
  }
  for (const auto& [field, value] : {std::pair{"v_max", limits.v_max}, std::pair{"a_max", limits.a_max},
                                     std::pair{"d_max", limits.d_max}, std::pair{"j_max", limits.j_max}}) {
    if (Status s = check_value(field, value, true); !s.ok()) return s;
  }
  return {};
}

Status validate(const State& start, double target, const Limits& limits) noexcept {
  const auto in_range = [](double x) { return std::fabs(x) <= kMaxMagnitude; };  // false on NaN
  if (in_range(start.p) && in_range(start.v) && in_range(start.a) && in_range(target)) {
    return validate(limits);
  }
  for (const auto& [field, value] : {std::pair{"start.p", start.p}, std::pair{"start.v", start.v},
                                     std::pair{"start.a", start.a}, std::pair{"target", target}}) {
    if (Status s = check_value(field, value, false); !s.ok()) return s;
  }
  return validate(limits);
}

Status validate(const PositionRange& range, double target) noexcept {
  for (const auto& [field, value] :
       {std::pair{"q_min", range.q_min}, std::pair{"q_max", range.q_max}}) {
    if (Status s = check_value(field, value, false); !s.ok()) return s;
  }
  if (!(range.q_min <= range.q_max)) return {Result::OutsideRange, "q_min", range.q_min};
  if (!(target >= range.q_min)) return {Result::OutsideRange, "target", target};
  if (!(target <= range.q_max)) return {Result::OutsideRange, "target", target};
  return {};
}

std::string describe(const Status& status) {
  if (status.ok()) return "ok";
  char value[48];
  std::snprintf(value, sizeof value, "%.17g", status.value);
  std::string where = status.axis >= 0 ? "axis " + std::to_string(status.axis) + ": " : "";
  std::string what;
  switch (status.result) {
    case Result::NotFinite: what = " is not a finite number"; break;
    case Result::NonPositiveLimit: what = " must be positive"; break;
    case Result::OutOfRange:
      what = " is outside the accepted magnitudes (|x| <= 1e9, limits >= 1e-9)";
      break;
    case Result::InvalidDuration: what = " is not a feasible duration"; break;
    case Result::CapacityExceeded: what = " exceeds the fixed storage"; break;
    case Result::NoSolution: what = ": no solution found (numerical safeguard)"; break;
    case Result::OutsideRange:
      what = " is outside the position range (or the range is empty: q_min > q_max)";
      break;
    case Result::PositionLimit:
      what = " is reached: the start cannot stop inside the position range (the output is the "
             "full stop)";
      break;
    case Result::Ok: break;
  }
  return where + status.field + " = " + value + what;
}

}  // namespace mla::otg
