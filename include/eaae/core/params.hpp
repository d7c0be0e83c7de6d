#pragma once
// One field list per parameter struct, after Drake's Serialize idiom. A struct declares
//
//   template <typename Archive>
//   void Serialize(Archive* a) {
//     a->Visit(Param{"max_time_s", &max_time_s, OpenClosed(0, 1e6), "mission length limit"});
//   }
//
// and every archive walks that one list: validation here, YAML reading, writing, key checking
// and the reference table in io. A field therefore cannot be read but not written, or checked
// under another name than the one it is read by.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "eaae/core/error.hpp"
#include "eaae/core/types.hpp"

namespace eaae {

/// The allowed values of a number: an interval whose ends are each closed, open or absent.
struct Range {
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{false};
  bool hi_open{false};
  const char* note{nullptr};  ///< said after the interval, e.g. "(negative: measured)"
  /// Finite and inside the interval.
  bool Contains(double v) const;
  /// "> 0", ">= 1", "<= 10", "in (0, 1e6]", "finite"; then the note.
  std::string Describe() const;
};
Range Finite();
Range Gt(double lo);
Range Ge(double lo);
Range Le(double hi);
Range Closed(double lo, double hi);
Range OpenClosed(double lo, double hi);
Range ClosedOpen(double lo, double hi);
Range Open(double lo, double hi);
/// The same range, described with a note.
Range Noted(Range r, const char* note);

/// One named field of a parameter struct. Numbers (double, int, std::uint64_t: integers a
/// double holds) and vectors (Vec3, Vec4, four Vec3: each component) are checked against
/// `range`; bools take any value. A `required` field must be given when its section is read
/// (a quadrotor, read whole); the others keep their value when absent.
template <typename T>
struct Param {
  const char* name;
  T* value;
  Range range;
  const char* doc;
  bool required{false};
};
template <typename T>
Param(const char*, T*, Range, const char*) -> Param<T>;
template <typename T>
Param(const char*, T*, Range, const char*, bool) -> Param<T>;

/// A nested struct with its own field list (a config file's section, the quadrotor's
/// controller): its keys are `name.field`. A `required` section must be given.
template <typename P>
struct Section {
  const char* name;
  P* value;
  const char* doc;
  bool required{false};
};
template <typename P>
Section(const char*, P*, const char*) -> Section<P>;
template <typename P>
Section(const char*, P*, const char*, bool) -> Section<P>;

/// `prefix.name`, or `name` at the top level (an empty prefix).
std::string JoinKey(const std::string& prefix, const char* name);

/// A field that takes one of a few named values.
template <typename E>
struct Choice {
  E value;
  const char* name;
};
/// An enum's one table of names (Choice entries): the name of `value`, or `missing` when the
/// table does not hold it.
template <typename E, size_t N>
constexpr const char* NameIn(const Choice<E> (&table)[N], E value,
                             const char* missing = "unknown") {
  for (const Choice<E>& c : table) {
    if (c.value == value) return c.name;
  }
  return missing;
}
/// The value the table names `name`; nullopt for any other text.
template <typename E, size_t N>
constexpr std::optional<E> ValueIn(const Choice<E> (&table)[N], std::string_view name) {
  for (const Choice<E>& c : table) {
    if (name == c.name) return c.value;
  }
  return std::nullopt;
}
template <typename E>
struct ChoiceParam {
  const char* name;
  E* value;
  std::span<const Choice<E>> choices;
  const char* doc;
  /// The name of the current value; nullptr when it is none of the choices.
  const char* Current() const {
    for (const Choice<E>& c : choices) {
      if (c.value == *value) return c.name;
    }
    return nullptr;
  }
  std::string Names() const {
    std::string s;
    for (const Choice<E>& c : choices) s += (s.empty() ? "" : ", ") + std::string(c.name);
    return s;
  }
};
template <typename E, size_t N>
ChoiceParam(const char*, E*, std::span<const Choice<E>, N>, const char*) -> ChoiceParam<E>;

/// A string field whose values are the names a registry holds (policies, planners).
struct NameParam {
  const char* name;
  std::string* value;
  std::vector<std::string> (*names)();  ///< by value: a registry may grow at run time
  const char* doc;
};

/// A list of nested structs, each with its own field list (the plant's payload events): a
/// config file's sequence of maps under `name`; each element's keys are `name[i].field`.
template <typename P>
struct SectionList {
  const char* name;
  std::vector<P>* value;
  const char* doc;
};
template <typename P>
SectionList(const char*, std::vector<P>*, const char*) -> SectionList<P>;

/// One named field of a result a file is written from (results.csv's columns, summary.json's
/// timings): its name in the file and, for a number, the decimals a table writes it with.
/// Result structs list theirs in a Serialize of Field visits, as parameters do with Param.
template <typename T>
struct Field {
  const char* name;
  T* value;
  int decimals{0};
  bool null{false};  ///< the value does not apply (no landing, say): written as null
};
template <typename T>
Field(const char*, T*) -> Field<T>;
template <typename T>
Field(const char*, T*, int) -> Field<T>;
template <typename T>
Field(const char*, T*, int, bool) -> Field<T>;

/// A nested result struct with its own Field list (summary.json's `battery`), written as an
/// object under `name`; left out when `present` is false.
template <typename T>
struct Group {
  const char* name;
  T* value;
  bool present{true};
};
template <typename T>
Group(const char*, T*) -> Group<T>;
template <typename T>
Group(const char*, T*, bool) -> Group<T>;

/// A list of result structs with Field lists (summary.json's `sorties`): an array of objects.
template <typename T>
struct GroupList {
  const char* name;
  std::vector<T>* value;
  bool present{true};
};
template <typename T>
GroupList(const char*, std::vector<T>*) -> GroupList<T>;
template <typename T>
GroupList(const char*, std::vector<T>*, bool) -> GroupList<T>;

/// Walks a field list and throws ParameterError("PREFIX.NAME = VALUE must be ...") at the first
/// value outside its range.
class ValidateArchive {
 public:
  explicit ValidateArchive(std::string prefix) : prefix_(std::move(prefix)) {}
  void Visit(const Param<double>& p) { Check(p.name, *p.value, p.range); }
  void Visit(const Param<int>& p) { Check(p.name, *p.value, p.range); }
  void Visit(const Param<std::uint64_t>& p) {
    Check(p.name, static_cast<double>(*p.value), p.range);
  }
  void Visit(const Param<bool>&) {}
  void Visit(const Param<Vec3>& p);
  void Visit(const Param<Vec4>& p);
  void Visit(const Param<std::array<Vec3, 4>>& p);
  /// A section's fields, under `prefix.name` (its cross-field checks are its owner's Validate).
  template <typename P>
  void Visit(const Section<P>& p) {
    ValidateArchive inner(JoinKey(prefix_, p.name));
    p.value->Serialize(&inner);
  }
  template <typename P>
  void Visit(const SectionList<P>& p) {
    for (size_t i = 0; i < p.value->size(); ++i) {
      ValidateArchive inner(JoinKey(prefix_, p.name) + "[" + std::to_string(i) + "]");
      (*p.value)[i].Serialize(&inner);
    }
  }
  template <typename E>
  void Visit(const ChoiceParam<E>& p) {
    if (p.Current() == nullptr) {
      throw ParameterError(JoinKey(prefix_, p.name) + " must be one of " + p.Names());
    }
  }
  void Visit(const NameParam& p);

 private:
  void Check(const char* name, double value, const Range& range) const;
  std::string prefix_;
};

/// Validates every field of `params` (a struct with Serialize) under the section name `prefix`.
template <typename P>
void ValidateFields(const P& params, const std::string& prefix) {
  P copy = params;  // Serialize takes the fields by pointer; validation changes none
  ValidateArchive archive(prefix);
  copy.Serialize(&archive);
}

/// The field names of a struct, in order.
class NamesArchive {
 public:
  template <typename F>
  void Visit(const F& p) {
    names.emplace_back(p.name);
  }
  std::vector<std::string> names;
};
template <typename P>
std::vector<std::string> FieldNames(const P& params) {
  P copy = params;
  NamesArchive archive;
  copy.Serialize(&archive);
  return archive.names;
}

/// Every value of a field list in order, numbers as doubles (a choice by its index, a list by
/// its length then its elements), names apart: two structs are equal field by field when their
/// flattenings are.
class FlattenArchive {
 public:
  template <typename T>
  void Visit(const Param<T>& p) {
    Add(*p.value);
  }
  template <typename P>
  void Visit(const Section<P>& p) {
    p.value->Serialize(this);
  }
  template <typename P>
  void Visit(const SectionList<P>& p) {
    numbers.push_back(static_cast<double>(p.value->size()));
    for (P& element : *p.value) element.Serialize(this);
  }
  template <typename E>
  void Visit(const ChoiceParam<E>& p) {
    numbers.push_back(static_cast<double>(static_cast<int>(*p.value)));
  }
  void Visit(const NameParam& p) { names.push_back(*p.value); }
  std::vector<double> numbers;
  std::vector<std::string> names;

 private:
  void Add(double v) { numbers.push_back(v); }
  void Add(int v) { numbers.push_back(v); }
  void Add(std::uint64_t v) { numbers.push_back(static_cast<double>(v)); }
  void Add(bool v) { numbers.push_back(v ? 1.0 : 0.0); }
  template <int N>
  void Add(const Eigen::Matrix<double, N, 1>& v) {
    for (int i = 0; i < N; ++i) numbers.push_back(v[i]);
  }
  void Add(const std::array<Vec3, 4>& v) {
    for (const Vec3& x : v) Add(x);
  }
};
/// `a` and `b` hold the same value in every field of their list.
template <typename P>
bool SameFields(const P& a, const P& b) {
  P ca = a, cb = b;
  FlattenArchive fa, fb;
  ca.Serialize(&fa);
  cb.Serialize(&fb);
  return fa.numbers == fb.numbers && fa.names == fb.names;
}

/// A number field's range and description, for what takes a field's value from elsewhere
/// (a command-line flag) and must check it as the field list does.
struct FieldInfo {
  Range range;
  const char* doc{nullptr};
};
class FindArchive {
 public:
  explicit FindArchive(std::string name) : name_(std::move(name)) {}
  void Visit(const Param<double>& p) { Take(p.name, p.range, p.doc); }
  void Visit(const Param<int>& p) { Take(p.name, p.range, p.doc); }
  template <typename F>
  void Visit(const F&) {}
  std::optional<FieldInfo> found;

 private:
  void Take(const char* name, const Range& range, const char* doc) {
    if (name_ == name) found = FieldInfo{range, doc};
  }
  std::string name_;
};
/// The number field `name` of a struct's field list; std::logic_error if it has none (a
/// misspelt name in our own code).
template <typename P>
FieldInfo FindField(const P& params, const std::string& name) {
  P copy = params;
  FindArchive archive(name);
  copy.Serialize(&archive);
  if (!archive.found) throw std::logic_error("no number field " + name);
  return *archive.found;
}

}  // namespace eaae
