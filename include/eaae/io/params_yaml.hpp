#pragma once
// The YAML archives of the parameter field lists (eaae/core/params.hpp): one section of a
// config file read, written or described from a struct's Serialize, so the key check, the
// reader, the writer and the reference table cannot disagree.
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/io/quadrotor_yaml.hpp"
#include "eaae/io/yaml_reader.hpp"

namespace eaae::io {

/// Reads the fields present in a map; a field not given keeps its value, a required one not
/// given is an InputError. A section's keys are checked and its Validate run where it is read,
/// so an error names its own line.
class YamlReadArchive {
 public:
  explicit YamlReadArchive(const YamlMap& map) : map_(map) {}
  template <typename T>
  void Visit(const Param<T>& p) {
    if (!map_.Has(p.name)) {
      if (p.required) map_.Require(p.name);
      return;
    }
    Read(p.name, p.value);
  }
  void Visit(const NameParam& p) {
    if (map_.Has(p.name)) *p.value = map_.String(p.name);
  }
  template <typename E>
  void Visit(const ChoiceParam<E>& p) {
    if (!map_.Has(p.name)) return;
    const std::string name = map_.String(p.name);
    for (const Choice<E>& c : p.choices) {
      if (name == c.name) {
        *p.value = c.value;
        return;
      }
    }
    map_.Fail(p.name, fmt::format("must be {}, got '{}'", p.Names(), name.substr(0, 40)));
  }
  template <typename P>
  void Visit(const Section<P>& p);
  template <typename P>
  void Visit(const SectionList<P>& p);

 private:
  void Read(const char* key, double* v) const { *v = map_.Double(key); }
  void Read(const char* key, int* v) const { *v = map_.Int(key); }
  void Read(const char* key, bool* v) const { *v = map_.Bool(key, *v); }
  void Read(const char* key, std::uint64_t* v) const { *v = map_.Count(key); }
  void Read(const char* key, Vec3* v) const { *v = map_.Vector3(key); }
  void Read(const char* key, Vec4* v) const {
    const std::vector<double> d = map_.Doubles(key, 4);
    *v = Vec4(d[0], d[1], d[2], d[3]);
  }
  void Read(const char* key, std::array<Vec3, 4>* v) const {
    const std::vector<Vec3> points = map_.Vector3s(key, v->size());
    std::copy(points.begin(), points.end(), v->begin());
  }
  const YamlMap& map_;
};

/// Writes every field, in field-list order.
class YamlWriteArchive {
 public:
  explicit YamlWriteArchive(YAML::Emitter* out) : out_(*out) {}
  template <typename T>
  void Visit(const Param<T>& p) {
    out_ << YAML::Key << p.name << YAML::Value;
    Write(*p.value);
  }
  void Visit(const NameParam& p) { out_ << YAML::Key << p.name << YAML::Value << *p.value; }
  template <typename E>
  void Visit(const ChoiceParam<E>& p) {
    out_ << YAML::Key << p.name << YAML::Value << p.Current();
  }
  template <typename P>
  void Visit(const Section<P>& p) {
    out_ << YAML::Key << p.name << YAML::Value << YAML::BeginMap;
    p.value->Serialize(this);
    out_ << YAML::EndMap;
  }
  template <typename P>
  void Visit(const SectionList<P>& p) {
    out_ << YAML::Key << p.name << YAML::Value;
    if (p.value->empty()) out_ << YAML::Flow;  // `name: []` on one line
    out_ << YAML::BeginSeq;
    for (P& element : *p.value) {
      out_ << YAML::Flow << YAML::BeginMap;
      element.Serialize(this);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }

 private:
  template <typename T>
  void Write(const T& v) {
    out_ << v;
  }
  // The shortest text that reads back as the same double, so a written config flies the same
  // mission when read again.
  void Write(double v) { out_ << fmt::format("{}", v); }
  template <int N>
  void Write(const Eigen::Matrix<double, N, 1>& v) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < N; ++i) Write(v[i]);
    out_ << YAML::EndSeq;
  }
  void Write(const std::array<Vec3, 4>& v) {
    out_ << YAML::BeginSeq;
    for (const Vec3& x : v) Write(x);
    out_ << YAML::EndSeq;
  }
  YAML::Emitter& out_;
};

/// One markdown table row per field: `section.key`, default, allowed values, meaning.
class MarkdownArchive {
 public:
  explicit MarkdownArchive(std::string section) : section_(std::move(section)) {}
  template <typename T>
  void Visit(const Param<T>& p) {
    Row(p.name, Shown(*p.value), Allowed(*p.value, p.range), p.doc);
  }
  void Visit(const NameParam& p) {
    std::string names;
    for (const std::string& n : p.names()) names += (names.empty() ? "" : ", ") + n;
    Row(p.name, *p.value, names, p.doc);
  }
  template <typename E>
  void Visit(const ChoiceParam<E>& p) {
    Row(p.name, p.Current(), p.Names(), p.doc);
  }
  template <typename P>
  void Visit(const Section<P>& p) {
    MarkdownArchive inner(JoinKey(section_, p.name));
    p.value->Serialize(&inner);
    rows_ += inner.rows();
  }
  /// The list's row (its default as a count), then its elements' fields under `name[]`.
  template <typename P>
  void Visit(const SectionList<P>& p) {
    Row(p.name, fmt::format("{} entries", p.value->size()), "a list of maps", p.doc);
    MarkdownArchive inner(JoinKey(section_, p.name) + "[]");
    P element{};
    element.Serialize(&inner);
    rows_ += inner.rows();
  }
  const std::string& rows() const { return rows_; }

 private:
  template <typename T>
  static std::string Shown(const T& v) {
    return fmt::format("{}", v);
  }
  static std::string Shown(bool v) { return v ? "true" : "false"; }
  template <int N>
  static std::string Shown(const Eigen::Matrix<double, N, 1>& v) {
    return fmt::format("[{}]", fmt::join(v.data(), v.data() + N, ", "));
  }
  static std::string Shown(const std::array<Vec3, 4>& v) {
    std::vector<std::string> each;
    for (const Vec3& x : v) each.push_back(Shown(x));
    return fmt::format("[{}]", fmt::join(each, ", "));
  }
  template <typename T>
  static std::string Allowed(const T&, const Range& r) {
    return r.Describe();
  }
  static std::string Allowed(bool, const Range&) { return "true, false"; }
  static std::string Allowed(std::uint64_t, const Range& r) { return "integers " + r.Describe(); }
  template <int N>
  static std::string Allowed(const Eigen::Matrix<double, N, 1>&, const Range& r) {
    return "each " + r.Describe();
  }
  static std::string Allowed(const std::array<Vec3, 4>&, const Range& r) {
    return "4 x 3, each " + r.Describe();
  }
  void Row(const char* name, const std::string& value, const std::string& allowed,
           const char* doc) {
    rows_ += fmt::format("| `{}` | {} | {} | {} |\n", JoinKey(section_, name), value, allowed, doc);
  }
  std::string section_;
  std::string rows_;
};

/// Reads one section: unknown keys, bad values and out-of-range values are InputErrors naming
/// the file, line and key.
template <typename P>
void ReadSection(const YamlMap& map, const std::string& section, P* params) {
  map.AllowOnly(FieldNames(*params));
  YamlReadArchive reader(map);
  params->Serialize(&reader);
  ValidateAt(map, section, [&] { params->Validate(); });
}

template <typename P>
void YamlReadArchive::Visit(const Section<P>& p) {
  if (!map_.Has(p.name)) {
    if (p.required) map_.Require(p.name);
    return;
  }
  ReadSection(map_.Map(p.name), JoinKey(map_.path(), p.name), p.value);
}

template <typename P>
void YamlReadArchive::Visit(const SectionList<P>& p) {
  if (!map_.Has(p.name)) return;
  p.value->clear();
  if (map_.node()[p.name].IsNull()) return;
  const std::vector<YAML::Node> nodes = map_.Sequence(p.name);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = fmt::format("{}[{}]", p.name, i);
    P element{};
    ReadSection(YamlMap(nodes[i], map_.file(), JoinKey(map_.path(), where.c_str())),
                JoinKey(map_.path(), where.c_str()), &element);
    p.value->push_back(element);
  }
}

/// Writes one section as `section: {every field}`.
template <typename P>
void WriteSection(YAML::Emitter* out, const std::string& section, const P& params) {
  P copy = params;
  *out << YAML::Key << section << YAML::Value << YAML::BeginMap;
  YamlWriteArchive writer(out);
  copy.Serialize(&writer);
  *out << YAML::EndMap;
}

/// The section's reference table rows, defaults from `params`.
template <typename P>
std::string MarkdownRows(const std::string& section, const P& params) {
  P copy = params;
  MarkdownArchive archive(section);
  copy.Serialize(&archive);
  return archive.rows();
}

}  // namespace eaae::io
