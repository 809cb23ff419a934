#include "mla/otg/batch_csv.hpp"

#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "mla/core/parse.hpp"

namespace mla::otg {
namespace {

constexpr std::array<const char*, 11> kColumns = {"case", "p0",   "v0",   "a0",   "target", "vmax",
                                                  "amax", "dmax", "jmax", "qmin", "qmax"};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void refuse(int line, const std::string& what) {
  throw std::invalid_argument("line " + std::to_string(line) + ": " + what);
}

BatchProblem parse_line(std::string_view line, int number, std::size_t columns) {
  std::array<std::string_view, kColumns.size()> fields;
  std::size_t count = 0, begin = 0;
  for (;;) {
    const std::size_t comma = line.find(',', begin);
    const std::string_view field =
        trim(line.substr(begin, comma == std::string_view::npos ? line.npos : comma - begin));
    if (count < columns) fields[count] = field;
    ++count;
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  if (count != columns) {
    refuse(number, "expected " + std::to_string(columns) + " fields (" +
                       (columns == kColumns.size() ? kBatchHeaderWithRange : kBatchHeader) +
                       "), got " + std::to_string(count));
  }
  BatchProblem p;
  p.line = number;
  const std::string_view id = fields[0];
  if (id.empty()) refuse(number, "case is empty");
  for (const char c : id) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      refuse(number, "case = '" + core::printable(id) + "' must be printable ASCII");
    }
  }
  p.case_id = std::string(id);
  std::array<double, kColumns.size() - 1> values{};
  for (std::size_t i = 1; i < columns; ++i) {
    const std::optional<double> value = core::parse_double(fields[i]);
    if (!value) {
      refuse(number, std::string(kColumns[i]) + " = '" + core::printable(fields[i]) +
                         "' is not a decimal number");
    }
    values[i - 1] = *value;
  }
  p.start = {values[0], values[1], values[2]};
  p.target = values[3];
  p.limits = {.v_max = values[4], .a_max = values[5], .d_max = values[6], .j_max = values[7]};
  if (columns == kColumns.size()) {
    p.has_range = true;
    p.range = {values[8], values[9]};
  }
  return p;
}

}  // namespace

std::vector<BatchProblem> parse_batch_csv(std::string_view text) {
  std::vector<BatchProblem> problems;
  int number = 0;
  bool header = true;
  std::size_t columns = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    ++number;
    if (header) {
      std::string compact;  // the header, blanks removed
      for (const char c : line) {
        if (c != ' ' && c != '\t' && c != '\r') compact += c;
      }
      if (compact == kBatchHeader) {
        columns = kColumns.size() - 2;
      } else if (compact == kBatchHeaderWithRange) {
        columns = kColumns.size();
      } else {
        refuse(number, "header is '" + core::printable(trim(line), 80) + "'; expected '" +
                           kBatchHeader + "' (or with ',qmin,qmax')");
      }
      header = false;
      continue;
    }
    if (trim(line).empty()) continue;
    problems.push_back(parse_line(line, number, columns));
  }
  if (header) throw std::invalid_argument(std::string("empty input; expected the header '") +
                                          kBatchHeader + "'");
  return problems;
}

}  // namespace mla::otg
