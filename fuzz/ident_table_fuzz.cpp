// Fuzz harness of the identification tools' CSV tables (mla/ident/table.hpp): any text is either
// refused with a std::invalid_argument or gives a table whose columns all have one value per row,
// every value finite, its key column strictly increasing, and whose uniform-sampling check
// either refuses it or returns a finite, positive frequency.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "mla/ident/table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mla::ident::Table table;
  try {
    table = mla::ident::parse_table(text, "fuzz.csv", "t");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (table.columns.size() != table.names.size()) __builtin_trap();
  for (const auto& column : table.columns) {
    if (column.size() != table.rows()) __builtin_trap();
    for (const double v : column) {
      if (!std::isfinite(v)) __builtin_trap();
    }
  }
  const auto& t = table.column("t");
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) __builtin_trap();  // the key strictly increases
  }
  try {
    const double fs = mla::ident::check_uniform_sampling(table);
    if (!(std::isfinite(fs) && fs > 0.0)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
