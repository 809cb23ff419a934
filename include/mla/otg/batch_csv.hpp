// The input of `mla otg batch`: CSV problems, one axis per line, under the header
// `case,p0,v0,a0,target,vmax,amax,dmax,jmax` (SI units of the axis: m, m/s, m/s^2, m/s^3 or
// rad, ...), optionally followed by `,qmin,qmax` (the axis' position range, same unit as p0).
// Strict: every line has the header's fields; `case` is non-empty printable ASCII; every
// other field is one decimal number (core::parse_double: no "0x10", "inf", "nan" or trailing
// text); spaces, tabs and a carriage return around a field are ignored, and so are blank
// lines. The first malformed line refuses the whole input. Whether a problem is solvable (its
// limits positive, its magnitudes accepted) is for the generator to say (otg::validate).
// Not real-time (allocates).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mla/otg/types.hpp"

namespace mla::otg {

inline constexpr const char* kBatchHeader = "case,p0,v0,a0,target,vmax,amax,dmax,jmax";
inline constexpr const char* kBatchHeaderWithRange =
    "case,p0,v0,a0,target,vmax,amax,dmax,jmax,qmin,qmax";

struct BatchProblem {
  std::string case_id;  // printable ASCII, no comma
  int line = 0;         // line number in the input (the header is line 1)
  State start;
  double target = 0.0;
  Limits limits;
  bool has_range = false;  // the qmin, qmax columns are present
  PositionRange range;
};

// The problems of the text, in input order. Throws std::invalid_argument naming the line, the
// field and its (printable, shortened) value, e.g. "line 3: a0 = '0x10' is not a decimal
// number", or "line 1: header is 'a,b'; expected 'case,p0,...'", or "empty input".
[[nodiscard]] std::vector<BatchProblem> parse_batch_csv(std::string_view text);

}  // namespace mla::otg
