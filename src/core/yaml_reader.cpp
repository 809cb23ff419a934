#include "mla/core/yaml_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "mla/core/parse.hpp"

namespace mla::core {
namespace {

int line_of(const YAML::Node& node) {
  return node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
}

std::string quoted(const YAML::Node& node) {
  if (node.IsScalar()) {
    std::string text = "'";
    text += printable(node.Scalar());
    text += '\'';
    return text;
  }
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

std::string known_list(const std::vector<std::string>& known) {
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  return list;
}

}  // namespace

std::string format_number(double value, int significant_digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
  return buffer;
}

YAML::Node parse_yaml(std::string_view text, const std::string& source) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                                std::to_string(e.mark.column + 1) + ": YAML syntax: " + e.msg);
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string path, std::string source,
                 std::vector<std::string> known)
    : node_(node), path_(std::move(path)), source_(std::move(source)), known_(std::move(known)) {
  const std::string what = path_.empty() ? "the document" : path_;
  if (!node_.IsMap()) {
    throw std::invalid_argument(source_ + ":" + std::to_string(std::max(1, line_of(node_))) +
                                ": " + what + ": expected a mapping, got " + quoted(node_));
  }
  std::map<std::string, int> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) fail_at(kv.first, what, "a key must be a plain name");
    const std::string key = kv.first.Scalar();
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      fail_at(kv.first, full(printable(key)),
              "is not a known key (known: " + known_list(known_) + ")");
    }
    const auto [it, inserted] = seen.emplace(key, line_of(kv.first));
    if (!inserted) {
      fail_at(kv.first, full(key),
              "appears twice (first on line " + std::to_string(it->second) + ")");
    }
  }
}

bool YamlMap::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

std::string YamlMap::full(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

int YamlMap::line(const std::string& key) const {
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return line_of(kv.first);
  }
  return std::max(1, line_of(node_));
}

void YamlMap::fail(const std::string& key, const std::string& what) const {
  throw std::invalid_argument(source_ + ":" + std::to_string(line(key)) + ": " + full(key) +
                              ": " + what);
}

void YamlMap::fail_at(const YAML::Node& node, const std::string& path,
                      const std::string& what) const {
  const int l = line_of(node);
  throw std::invalid_argument(source_ + ":" + std::to_string(l > 0 ? l : line_of(node_)) + ": " +
                              path + ": " + what);
}

YamlMap YamlMap::map(const std::string& key, std::vector<std::string> known) const {
  if (!has(key)) fail(key, "missing (a mapping with: " + known_list(known) + ")");
  return YamlMap(node_[key], full(key), source_, std::move(known));
}

std::optional<YamlMap> YamlMap::optional_map(const std::string& key,
                                             std::vector<std::string> known) const {
  if (!has(key)) return std::nullopt;
  return YamlMap(node_[key], full(key), source_, std::move(known));
}

YAML::Node YamlMap::required_scalar(const std::string& key, const char* expected) const {
  if (!has(key)) fail(key, std::string("missing (expected ") + expected + ")");
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail_at(n, full(key), std::string("expected ") + expected + ", got " + quoted(n));
  return n;
}

double YamlMap::scalar_number(const YAML::Node& n, const std::string& path, double lo,
                              double hi) const {
  if (!n.IsScalar()) fail_at(n, path, "expected a number, got " + quoted(n));
  const auto v = parse_double(n.Scalar());
  if (!v) fail_at(n, path, "expected a finite decimal number, got " + quoted(n));
  if (*v < lo || *v > hi) {
    fail_at(n, path, "= " + format_number(*v) + " is out of range [" + format_number(lo) + ", " +
                         format_number(hi) + "]");
  }
  return *v;
}

double YamlMap::number(const std::string& key, double lo, double hi) const {
  return scalar_number(required_scalar(key, "a number"), full(key), lo, hi);
}

std::int64_t YamlMap::integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
  const YAML::Node n = required_scalar(key, "an integer");
  const auto v = parse_int64(n.Scalar());
  if (!v) fail_at(n, full(key), "expected an integer, got " + quoted(n));
  if (*v < lo || *v > hi) {
    fail_at(n, full(key), "= " + std::to_string(*v) + " is out of range [" + std::to_string(lo) +
                              ", " + std::to_string(hi) + "]");
  }
  return *v;
}

std::string YamlMap::text(const std::string& key) const {
  return required_scalar(key, "a text").Scalar();
}

bool YamlMap::boolean(const std::string& key) const {
  const YAML::Node n = required_scalar(key, "true or false");
  const std::string& s = n.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  fail_at(n, full(key), "expected true or false, got " + quoted(n));
}

std::string YamlMap::choice(const std::string& key,
                            std::initializer_list<std::string_view> choices) const {
  const YAML::Node n = required_scalar(key, "a name");
  const std::string& s = n.Scalar();
  std::string list;
  for (const auto c : choices) {
    if (s == c) return s;
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  fail_at(n, full(key), "expected one of " + list + ", got " + quoted(n));
}

std::vector<double> YamlMap::numbers(const std::string& key, int count, double lo,
                                     double hi) const {
  if (!has(key)) fail(key, "missing (expected a list of numbers)");
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail_at(n, full(key), "expected a list of numbers, got " + quoted(n));
  if (count >= 0 && n.size() != static_cast<std::size_t>(count)) {
    fail_at(n, full(key), "expected " + std::to_string(count) + " numbers, got " +
                              std::to_string(n.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(scalar_number(n[i], full(key) + "[" + std::to_string(i) + "]", lo, hi));
  }
  return out;
}

bool YamlMap::read(const std::string& key, double& value, double lo, double hi) const {
  if (!has(key)) return false;
  value = number(key, lo, hi);
  return true;
}

bool YamlMap::read(const std::string& key, int& value, int lo, int hi) const {
  if (!has(key)) return false;
  value = static_cast<int>(integer(key, lo, hi));
  return true;
}

bool YamlMap::read(const std::string& key, std::uint64_t& value) const {
  if (!has(key)) return false;
  const YAML::Node n = required_scalar(key, "a non-negative integer");
  const auto v = parse_uint64(n.Scalar());
  if (!v) fail_at(n, full(key), "expected an integer in [0, 2^64 - 1], got " + quoted(n));
  value = *v;
  return true;
}

bool YamlMap::read(const std::string& key, std::string& value) const {
  if (!has(key)) return false;
  value = text(key);
  return true;
}

bool YamlMap::read(const std::string& key, bool& value) const {
  if (!has(key)) return false;
  value = boolean(key);
  return true;
}

}  // namespace mla::core
