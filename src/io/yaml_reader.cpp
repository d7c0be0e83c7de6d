#include "eaae/io/yaml_reader.hpp"

#include <fmt/format.h>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "eaae/core/error.hpp"

namespace eaae::io {
namespace {
int LineOfNode(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }
}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\0') {
      const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + i, '\n'));
      throw InputError(file, line, "binary bytes; expected YAML text");
    }
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw InputError(file, 0, std::string("YAML: ") + e.what());
  }
}

std::string ReadTextFile(const std::string& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "cannot read file");
  std::string s = buffer.str();
  if (s.size() > max_bytes) {
    throw InputError(path, 0,
                     fmt::format("file too large ({} bytes, limit {})", s.size(), max_bytes));
  }
  return s;
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw InputError(file_, LineOfNode(node_),
                     path_.empty() ? std::string("expected a YAML mapping at the top level")
                                   : fmt::format("'{}' must be a mapping", path_));
  }
}

std::string YamlMap::KeyPath(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

void YamlMap::Fail(const char* key, const std::string& message) const {
  const YAML::Node n = Has(key) ? node_[key] : node_;
  throw InputError(file_, LineOfNode(n), fmt::format("'{}': {}", KeyPath(key), message));
}

void YamlMap::FailAt(const YAML::Node& at, const std::string& message) const {
  throw InputError(file_, LineOfNode(at), message);
}

void YamlMap::AllowOnly(std::initializer_list<const char*> allowed) const {
  AllowOnly(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlMap::AllowOnly(const std::vector<std::string>& allowed) const {
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) FailAt(kv.first, "keys must be plain names");
    const std::string k = kv.first.Scalar();
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string names;
      for (const std::string& a : allowed) names += (names.empty() ? "" : ", ") + a;
      FailAt(kv.first, fmt::format("unknown key '{}' (allowed: {})", KeyPath(k.c_str()), names));
    }
  }
}

bool YamlMap::Has(const char* key) const {
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return true;
  }
  return false;
}

int YamlMap::Line() const { return LineOfNode(node_); }
int YamlMap::LineOf(const char* key) const { return Has(key) ? LineOfNode(node_[key]) : Line(); }

YAML::Node YamlMap::Get(const char* key) const {
  if (!Has(key)) throw InputError(file_, Line(), fmt::format("missing key '{}'", KeyPath(key)));
  return node_[key];
}

double YamlMap::ToDouble(const YAML::Node& n, const std::string& what) const {
  if (!n.IsScalar()) FailAt(n, fmt::format("'{}' must be a number", what));
  const std::string& s = n.Scalar();
  double v = 0.0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (s.empty() || ec != std::errc() || ptr != last) {
    FailAt(n, fmt::format("'{}' must be a number, got '{}'", what, s.substr(0, 40)));
  }
  if (!std::isfinite(v)) FailAt(n, fmt::format("'{}' must be finite, got '{}'", what, s));
  return v;
}

double YamlMap::Double(const char* key) const { return ToDouble(Get(key), KeyPath(key)); }
double YamlMap::Double(const char* key, double fallback) const {
  return Has(key) ? Double(key) : fallback;
}

int YamlMap::Int(const char* key) const {
  const double v = Double(key);
  if (v != std::floor(v) || std::abs(v) > 2e9) Fail(key, "must be an integer");
  return static_cast<int>(v);
}
int YamlMap::Int(const char* key, int fallback) const { return Has(key) ? Int(key) : fallback; }

bool YamlMap::Bool(const char* key, bool fallback) const {
  if (!Has(key)) return fallback;
  const YAML::Node n = Get(key);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
  }
  Fail(key, "must be true or false");
}

std::string YamlMap::String(const char* key) const {
  const YAML::Node n = Get(key);
  if (!n.IsScalar()) Fail(key, "must be a string");
  return n.Scalar();
}
std::string YamlMap::String(const char* key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

std::vector<double> YamlMap::Doubles(const char* key, size_t expected) const {
  const YAML::Node n = Get(key);
  if (!n.IsSequence() || n.size() != expected) {
    Fail(key, fmt::format("must be a list of {} numbers", expected));
  }
  std::vector<double> out;
  for (size_t i = 0; i < expected; ++i) out.push_back(ToDouble(n[i], KeyPath(key)));
  return out;
}

std::uint64_t YamlMap::Count(const char* key) const {
  constexpr double kMaxExact = 9e15;  // integers a double holds exactly
  const double v = Double(key);
  if (v < 0.0 || v != std::floor(v) || v > kMaxExact) Fail(key, "must be a non-negative integer");
  return static_cast<std::uint64_t>(v);
}

Vec3 YamlMap::Vector3(const char* key) const {
  const auto v = Doubles(key, 3);
  return Vec3(v[0], v[1], v[2]);
}

std::vector<Vec3> YamlMap::Vector3s(const char* key, size_t expected) const {
  const std::vector<YAML::Node> items = Sequence(key);
  if (items.size() != expected) Fail(key, fmt::format("must list exactly {} points", expected));
  std::vector<Vec3> out;
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string what = fmt::format("{}[{}]", KeyPath(key), i);
    if (!items[i].IsSequence() || items[i].size() != 3) {
      FailAt(items[i], fmt::format("'{}' must be a list of 3 numbers", what));
    }
    Vec3 p;
    for (int j = 0; j < 3; ++j) p[j] = ToDouble(items[i][j], what);
    out.push_back(p);
  }
  return out;
}

YamlMap YamlMap::Map(const char* key) const { return YamlMap(Get(key), file_, KeyPath(key)); }

std::vector<YAML::Node> YamlMap::Sequence(const char* key) const {
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "must be a list");
  std::vector<YAML::Node> out;
  for (const auto& item : n) out.push_back(item);
  return out;
}

}  // namespace eaae::io
