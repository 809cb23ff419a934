// Numeric CSV tables for the identification tools: recordings of a real arm or of the plant
// (a `t` column in seconds and named signal columns) and the tools' own outputs (frf.csv, keyed
// by f_hz). One header line of unique column names, then one row of decimal numbers per
// sample; '#' lines and blank lines are skipped. Every field is read strictly
// (mla/core/parse.hpp: "nan", "inf", "0x10", "" are refused), and every error names the file,
// the line, the column and the value.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mla::ident {

struct Table {
  std::string source;                        // the file name, for messages
  std::vector<std::string> names;            // header, in file order
  std::vector<std::vector<double>> columns;  // columns[c][row]
  std::vector<std::size_t> lines;            // 1-based file line of each row

  [[nodiscard]] std::size_t rows() const noexcept { return lines.size(); }
  // The column called `name`; throws std::invalid_argument naming the source and the columns
  // that are there.
  [[nodiscard]] const std::vector<double>& column(std::string_view name) const;
  [[nodiscard]] bool has(std::string_view name) const noexcept;
};

// Parses `text`. `key` names a column that must exist and strictly increase (t for recordings,
// f_hz for an FRF). Throws std::invalid_argument "SOURCE:LINE: column N (NAME): ..." for a
// missing, non-numeric or non-finite field, a wrong field count, a duplicate column name, a key
// that does not increase; and for fewer than `min_rows` rows.
[[nodiscard]] Table parse_table(std::string_view text, const std::string& source,
                                const std::string& key, std::size_t min_rows = 2);
// The same for a file (a folder, a missing or unreadable file: an error naming the path).
[[nodiscard]] Table read_table(const std::filesystem::path& path, const std::string& key,
                               std::size_t min_rows = 2);

// A recording: a table keyed by `t` (seconds).
[[nodiscard]] inline Table read_recording(const std::filesystem::path& path) {
  return read_table(path, "t");
}

// Checks that the recording's t is uniform and returns its sampling frequency (Hz): t_k must
// lie within 0.1 sample period of t_0 + k / fs for every k (no jitter, gap or drift of more
// than a tenth of a sample). With `fs_hz` the grid is 1 / fs_hz; without it, fs is
// (n - 1) / (t_last - t_0). Throws std::invalid_argument naming the file, the line, t and the
// expected grid time.
[[nodiscard]] double check_uniform_sampling(const Table& recording,
                                            std::optional<double> fs_hz = std::nullopt);

// Writes a table: header `names`, then rows of `columns` (same lengths) with 17 significant
// digits (exact round trip). Throws std::runtime_error naming the path on failure.
void write_table(const std::filesystem::path& path, const std::vector<std::string>& names,
                 const std::vector<const std::vector<double>*>& columns);

}  // namespace mla::ident
