#pragma once
// Strict YAML reading for eaae's files: every value typed and range-checked, every unknown key an
// error, every error an InputError naming the file and line.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "eaae/core/types.hpp"

namespace eaae::io {

/// Parses YAML text; InputError (with the line) on a syntax error.
YAML::Node ParseYaml(const std::string& text, const std::string& file);
/// Reads a whole file into a string; InputError when it cannot be read or is too large.
std::string ReadTextFile(const std::string& path, size_t max_bytes = 256u << 20);

/// A map node together with the file it came from and its dotted key path.
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string file, std::string path);
  /// Throws unless every key is one of `allowed`.
  void AllowOnly(std::initializer_list<const char*> allowed) const;
  void AllowOnly(const std::vector<std::string>& allowed) const;
  bool Has(const char* key) const;
  /// InputError "missing key 'PATH.key'" at this map's line unless the key is present.
  void Require(const char* key) const { (void)Get(key); }
  int Line() const;  ///< 1-based line of this map
  int LineOf(const char* key) const;

  double Double(const char* key) const;
  double Double(const char* key, double fallback) const;
  int Int(const char* key) const;
  int Int(const char* key, int fallback) const;
  bool Bool(const char* key, bool fallback) const;
  std::string String(const char* key) const;
  std::string String(const char* key, const std::string& fallback) const;
  /// A non-negative integer that a double holds exactly (at most 9e15).
  std::uint64_t Count(const char* key) const;
  Vec3 Vector3(const char* key) const;
  /// A list of `expected` lists of 3 numbers.
  std::vector<Vec3> Vector3s(const char* key, size_t expected) const;
  std::vector<double> Doubles(const char* key, size_t expected) const;
  YamlMap Map(const char* key) const;
  std::vector<YAML::Node> Sequence(const char* key) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }  ///< dotted key path; empty at the top
  const YAML::Node& node() const { return node_; }
  [[noreturn]] void Fail(const char* key, const std::string& message) const;
  [[noreturn]] void FailAt(const YAML::Node& at, const std::string& message) const;

 private:
  YAML::Node Get(const char* key) const;
  double ToDouble(const YAML::Node& n, const std::string& what) const;
  std::string KeyPath(const char* key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace eaae::io
