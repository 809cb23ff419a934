// The strict YAML reader of every project file (arm files, scenario files, ...): a mapping is
// read through YamlMap, which refuses unknown keys (listing the known ones), duplicate keys
// (naming both lines), and values of the wrong type or out of range. Every error is a
// std::invalid_argument "SOURCE:LINE: KEY.PATH: what, got 'VALUE'" with the line of the
// offending key or value. Numbers are read strictly (mla/core/parse.hpp): "0x10" or ".inf" is
// an error, not 16 or infinity.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mla::core {

// Parses YAML text; a syntax error names `source`, the line and the column.
[[nodiscard]] YAML::Node parse_yaml(std::string_view text, const std::string& source);

class YamlMap {
 public:
  // `node` must be a mapping whose keys are all in `known`; `path` is its key path ("" for the
  // document, "planning" or "links[2]" otherwise); `source` names the file in messages.
  YamlMap(const YAML::Node& node, std::string path, std::string source,
          std::vector<std::string> known);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] YAML::Node node(const std::string& key) const { return node_[key]; }
  [[nodiscard]] const YAML::Node& node() const noexcept { return node_; }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  // The key path of `key` in this mapping, e.g. "planning.horizon".
  [[nodiscard]] std::string full(const std::string& key) const;
  // The 1-based line of `key` in the source (of the mapping when the key is absent).
  [[nodiscard]] int line(const std::string& key) const;

  // A child mapping (required), or std::nullopt when the key is absent.
  [[nodiscard]] YamlMap map(const std::string& key, std::vector<std::string> known) const;
  [[nodiscard]] std::optional<YamlMap> optional_map(const std::string& key,
                                                    std::vector<std::string> known) const;

  // Required values: an error when missing.
  [[nodiscard]] double number(const std::string& key, double lo, double hi) const;
  [[nodiscard]] std::int64_t integer(const std::string& key, std::int64_t lo,
                                     std::int64_t hi) const;
  [[nodiscard]] std::string text(const std::string& key) const;
  [[nodiscard]] bool boolean(const std::string& key) const;
  // One of `choices` (e.g. "sine", "sea").
  [[nodiscard]] std::string choice(const std::string& key,
                                   std::initializer_list<std::string_view> choices) const;
  // A sequence of numbers in [lo, hi]; `count` >= 0 requires that many.
  [[nodiscard]] std::vector<double> numbers(const std::string& key, int count, double lo,
                                            double hi) const;

  // Optional values: left unchanged when the key is absent; true when it was present.
  bool read(const std::string& key, double& value, double lo, double hi) const;
  bool read(const std::string& key, int& value, int lo, int hi) const;
  bool read(const std::string& key, std::uint64_t& value) const;
  bool read(const std::string& key, std::string& value) const;
  bool read(const std::string& key, bool& value) const;

  // An error about `key` of this mapping, at its line.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // An error about an element of this mapping's value `node` (a sequence item, say).
  [[noreturn]] void fail_at(const YAML::Node& node, const std::string& path,
                            const std::string& what) const;

 private:
  [[nodiscard]] YAML::Node required_scalar(const std::string& key, const char* expected) const;
  [[nodiscard]] double scalar_number(const YAML::Node& node, const std::string& path,
                                     double lo, double hi) const;

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::vector<std::string> known_;
};

// A number formatted for messages: up to 6 significant digits by default (1e+308, 0.03, -2.5).
[[nodiscard]] std::string format_number(double value, int significant_digits = 6);

}  // namespace mla::core
