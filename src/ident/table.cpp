#include "mla/ident/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "mla/core/files.hpp"
#include "mla/core/parse.hpp"

namespace mla::ident {
namespace {

using core::printable;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(trim(line.substr(begin, comma == std::string_view::npos ? line.npos
                                                                              : comma - begin)));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return fields;
}

std::string where(const std::string& source, std::size_t line) {
  return source + ":" + std::to_string(line);
}

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string short_format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

bool Table::has(std::string_view name) const noexcept {
  return std::find(names.begin(), names.end(), name) != names.end();
}

const std::vector<double>& Table::column(std::string_view name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string present;
    for (const std::string& n : names) present += (present.empty() ? "" : ", ") + printable(n);
    throw std::invalid_argument(source + ": no column '" + printable(name) + "' (columns: " +
                                present + ")");
  }
  return columns[static_cast<std::size_t>(it - names.begin())];
}

Table parse_table(std::string_view text, const std::string& source, const std::string& key,
                  std::size_t min_rows) {
  Table table;
  table.source = source;
  std::size_t key_index = 0;
  bool header = false;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = split(line);
    if (!header) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string name(fields[c]);
        if (name.empty())
          throw std::invalid_argument(where(source, line_number) + ": column " +
                                      std::to_string(c + 1) + " of the header has no name");
        if (table.has(name))
          throw std::invalid_argument(where(source, line_number) + ": column " +
                                      std::to_string(c + 1) + ": duplicate column name '" +
                                      printable(name) + "'");
        table.names.push_back(name);
      }
      const auto it = std::find(table.names.begin(), table.names.end(), key);
      if (it == table.names.end()) (void)table.column(key);  // throws, naming the columns
      key_index = static_cast<std::size_t>(it - table.names.begin());
      table.columns.resize(table.names.size());
      header = true;
      continue;
    }
    if (fields.size() != table.names.size())
      throw std::invalid_argument(where(source, line_number) + ": " +
                                  std::to_string(fields.size()) + " fields, the header has " +
                                  std::to_string(table.names.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string prefix = where(source, line_number) + ": column " +
                                 std::to_string(c + 1) + " (" + printable(table.names[c]) + ")";
      if (fields[c].empty()) throw std::invalid_argument(prefix + ": missing sample");
      const std::optional<double> v = core::parse_double(fields[c]);
      if (!v)
        throw std::invalid_argument(prefix + ": '" + printable(fields[c]) +
                                    "' is not a finite decimal number");
      if (c == key_index && !table.lines.empty() && !(*v > table.columns[c].back()))
        throw std::invalid_argument(prefix + ": " + printable(fields[c]) +
                                    " does not increase (previous " +
                                    short_format(table.columns[c].back()) + " at line " +
                                    std::to_string(table.lines.back()) + ")");
      table.columns[c].push_back(*v);
    }
    table.lines.push_back(line_number);
  }
  if (!header) throw std::invalid_argument(source + ": no header line (empty file)");
  if (table.rows() < min_rows)
    throw std::invalid_argument(source + ": " + std::to_string(table.rows()) +
                                " rows, at least " + std::to_string(min_rows) + " needed");
  return table;
}

Table read_table(const std::filesystem::path& path, const std::string& key, std::size_t min_rows) {
  return parse_table(core::read_text_file(path), path.string(), key, min_rows);
}

double check_uniform_sampling(const Table& recording, std::optional<double> fs_hz) {
  const std::vector<double>& t = recording.column("t");
  const std::size_t n = t.size();
  if (n < 2) throw std::invalid_argument(recording.source + ": fewer than 2 samples");
  if (fs_hz && !(*fs_hz > 0.0 && std::isfinite(*fs_hz)))
    throw std::invalid_argument("sampling frequency " + short_format(*fs_hz) + " Hz must be > 0");
  const double dt = fs_hz ? 1.0 / *fs_hz : (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  for (std::size_t k = 1; k < n; ++k) {
    const double expected = t[0] + static_cast<double>(k) * dt;
    if (std::abs(t[k] - expected) > 0.1 * dt) {
      std::ostringstream os;
      os.precision(9);
      os << recording.source << ":" << recording.lines[k] << ": t = " << t[k]
         << " s is off the uniform grid t0 + k / fs = " << expected << " s (fs = " << 1.0 / dt
         << " Hz" << (fs_hz ? ", from --fs" : ", from the record's span")
         << "; tolerance 0.1 sample): the tool needs uniform sampling";
      throw std::invalid_argument(os.str());
    }
  }
  return 1.0 / dt;
}

void write_table(const std::filesystem::path& path, const std::vector<std::string>& names,
                 const std::vector<const std::vector<double>*>& columns) {
  if (names.size() != columns.size() || columns.empty())
    throw std::invalid_argument("write_table: one name per column");
  const std::size_t n = columns.front()->size();
  for (const auto* c : columns)
    if (c->size() != n) throw std::invalid_argument("write_table: columns of different lengths");
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  for (std::size_t c = 0; c < names.size(); ++c) out << (c ? "," : "") << names[c];
  out << "\n";
  std::string row;
  for (std::size_t i = 0; i < n; ++i) {
    row.clear();
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) row += ',';
      row += format((*columns[c])[i]);
    }
    out << row << "\n";
  }
  out.flush();
  if (!out) throw std::runtime_error("error while writing '" + path.string() + "'");
}

}  // namespace mla::ident
