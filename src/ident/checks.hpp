// What every identification tool checks of its inputs before any work, and how its messages
// print numbers.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

#include "mla/core/yaml_reader.hpp"  // format_number

namespace mla::ident::detail {

// Nine digits: samples a few microseconds apart stay distinct in the messages.
inline std::string num(double v) { return core::format_number(v, 9); }

// Throws std::invalid_argument unless `a` and `b` have the length of `key` (else `lengths`),
// every value is finite ("ITEM i is not finite"), and `key` strictly increases ("NAME does not
// increase at NAME = VALUE UNIT").
inline void check_series(std::span<const double> key, std::span<const double> a,
                         std::span<const double> b, const char* lengths, const char* item,
                         const char* name, const char* unit) {
  const std::size_t n = key.size();
  if (a.size() != n || b.size() != n) throw std::invalid_argument(lengths);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(key[i]) || !std::isfinite(a[i]) || !std::isfinite(b[i])) {
      throw std::invalid_argument(std::string(item) + " " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(key[i] > key[i - 1])) {
      throw std::invalid_argument(std::string(name) + " does not increase at " + name + " = " +
                                  num(key[i]) + " " + unit);
    }
  }
}

}  // namespace mla::ident::detail
