#pragma once
// Typed reading of the JSON files eaae writes and reads back (summary.json, decisions.json,
// batch.json): every problem an InputError naming the file and the field, never a nlohmann
// exception (which main would report as a run-time failure).
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "eaae/core/error.hpp"
#include "eaae/core/params.hpp"
#include "eaae/core/types.hpp"
#include "eaae/mission/termination.hpp"

namespace eaae::json_fields {

/// The document in `text`; InputError naming the file and the byte for a truncated or malformed
/// one (or a number past double's range).
inline nlohmann::json Parse(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, 0, fmt::format("not JSON (truncated or malformed at byte {})", e.byte));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, 0, fmt::format("not JSON: {}", e.what()));
  }
}

inline const char* TypeName(const nlohmann::json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_null()) return "null";
  if (j.is_array()) return "a list";
  return "an object";
}

/// One JSON object of a file, at a dotted path inside it ("" for the top level).
class Object {
 public:
  Object(const nlohmann::json& j, std::string file, std::string path)
      : j_(j), file_(std::move(file)), path_(std::move(path)) {
    if (!j_.is_object()) {
      throw InputError(
          file_, 0,
          path_.empty() ? fmt::format("not a JSON object but {}", TypeName(j_))
                        : fmt::format("field '{}' is {}, expected an object", path_, TypeName(j_)));
    }
  }

  const std::string& file() const { return file_; }
  std::string Where(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void Fail(const char* key, const std::string& message) const {
    // One line, whatever a value it quotes holds (a JSON string may hold a newline).
    std::string line = fmt::format("field '{}' {}", Where(key), message);
    for (char& c : line) {
      if (static_cast<unsigned char>(c) < 0x20) c = '?';
    }
    throw InputError(file_, 0, line);
  }

  /// Absent and null alike: a writer puts null for what does not apply (and for NaN).
  bool Has(const char* key) const {
    const auto it = j_.find(key);
    return it != j_.end() && !it->is_null();
  }
  const nlohmann::json& Get(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) Fail(key, "is missing");
    return *it;
  }

  double Number(const char* key) const {
    const nlohmann::json& v = Get(key);
    if (!v.is_number()) Fail(key, fmt::format("is {}, expected a number", TypeName(v)));
    return v.get<double>();
  }
  double Number(const char* key, double fallback) const {
    return Has(key) ? Number(key) : fallback;
  }
  /// A number or null.
  std::optional<double> NullableNumber(const char* key) const {
    if (!Has(key)) return std::nullopt;
    return Number(key);
  }

  /// A whole number in [lo, hi]; a float is taken only when it is whole (no silent rounding,
  /// no conversion of a value past the type's range).
  std::int64_t Integer(const char* key, std::int64_t lo, std::int64_t hi) const {
    const nlohmann::json& v = Get(key);
    const auto range = [&] { return fmt::format("a whole number in [{}, {}]", lo, hi); };
    if (v.is_number_unsigned()) {
      const std::uint64_t u = v.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi))
        Fail(key, fmt::format("is {}, expected {}", u, range()));
      return static_cast<std::int64_t>(u);
    }
    if (v.is_number_integer()) {
      const std::int64_t i = v.get<std::int64_t>();
      if (i < lo || i > hi) Fail(key, fmt::format("is {}, expected {}", i, range()));
      return i;
    }
    if (v.is_number_float()) {
      const double d = v.get<double>();
      // Past 2^53 a double is no exact whole number (and 2^63 itself would overflow the cast).
      if (!(d == std::floor(d) && std::abs(d) <= 9007199254740992.0 &&
            d >= static_cast<double>(lo) && d <= static_cast<double>(hi))) {
        Fail(key, fmt::format("is {}, expected {}", d, range()));
      }
      return static_cast<std::int64_t>(d);
    }
    Fail(key, fmt::format("is {}, expected {}", TypeName(v), range()));
  }
  /// A whole number >= 0 of the full unsigned range (a seed).
  std::uint64_t Unsigned(const char* key) const {
    const nlohmann::json& v = Get(key);
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    return static_cast<std::uint64_t>(Integer(key, 0, std::numeric_limits<std::int64_t>::max()));
  }
  std::int64_t Integer(const char* key, std::int64_t lo, std::int64_t hi,
                       std::int64_t fallback) const {
    return Has(key) ? Integer(key, lo, hi) : fallback;
  }
  std::optional<std::int64_t> NullableInteger(const char* key, std::int64_t lo,
                                              std::int64_t hi) const {
    if (!Has(key)) return std::nullopt;
    return Integer(key, lo, hi);
  }

  std::string String(const char* key) const {
    const nlohmann::json& v = Get(key);
    if (!v.is_string()) Fail(key, fmt::format("is {}, expected a string", TypeName(v)));
    return v.get<std::string>();
  }
  std::string String(const char* key, const std::string& fallback) const {
    return Has(key) ? String(key) : fallback;
  }

  bool Bool(const char* key) const {
    const nlohmann::json& v = Get(key);
    if (!v.is_boolean()) Fail(key, fmt::format("is {}, expected true or false", TypeName(v)));
    return v.get<bool>();
  }

  /// A sub-object; absent or null is none.
  std::optional<Object> Child(const char* key) const {
    if (!Has(key)) return std::nullopt;
    return Object(*j_.find(key), file_, Where(key));
  }
  const nlohmann::json& Array(const char* key) const {
    const nlohmann::json& v = Get(key);
    if (!v.is_array()) Fail(key, fmt::format("is {}, expected a list", TypeName(v)));
    return v;
  }
  /// A list of `n` numbers (a position).
  void Numbers(const char* key, size_t n) const {
    const nlohmann::json& v = Array(key);
    bool ok = v.size() == n;
    for (const nlohmann::json& x : v) ok = ok && x.is_number();
    if (!ok) Fail(key, fmt::format("is not a list of {} numbers", n));
  }

 private:
  const nlohmann::json& j_;
  std::string file_;
  std::string path_;
};

/// A result struct's whole field list (Field, Group, GroupList) as a JSON object.
class JsonWriter {
 public:
  template <typename T>
  void Visit(const Field<T>& f) {
    j[f.name] = f.null ? nlohmann::json() : Value(*f.value);
  }
  template <typename T>
  void Visit(const Group<T>& g) {
    if (g.present) j[g.name] = Of(*g.value);
  }
  template <typename T>
  void Visit(const GroupList<T>& g) {
    if (!g.present) return;
    nlohmann::json list = nlohmann::json::array();
    for (T& item : *g.value) list.push_back(Of(item));
    j[g.name] = std::move(list);
  }
  /// The object of `s`'s fields.
  template <typename S>
  static nlohmann::json Of(S& s) {
    JsonWriter w;
    s.Serialize(&w);
    return std::move(w.j);
  }

 private:
  template <typename T>
  static nlohmann::json Value(const T& v) {
    return v;
  }
  static nlohmann::json Value(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
  static nlohmann::json Value(const Termination& t) { return ToString(t); }
  static nlohmann::json Value(const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  }
  nlohmann::json j = nlohmann::json::object();
};

/// A count no file of ours holds more of (collisions, decisions, goals).
inline constexpr std::int64_t kMaxCount = 1000000000;

/// Reads the numbers of a result struct's Field list from an object (ReadNumbers).
struct NumbersReader {
  const Object& o;
  void Visit(const Field<double>& f) { *f.value = o.Number(f.name, *f.value); }
  void Visit(const Field<int>& f) {
    *f.value = static_cast<int>(o.Integer(f.name, 0, kMaxCount, *f.value));
  }
  void Visit(const Field<std::int64_t>& f) { *f.value = o.Integer(f.name, 0, kMaxCount, *f.value); }
  template <typename T>
  void Visit(const Group<T>&) {}  // the top level's numbers only
};

/// The numbers of a result struct's Field list read from `o` (its nested groups not); a field
/// not there keeps its value.
template <typename S>
void ReadNumbers(const Object& o, S* s) {
  NumbersReader reader{o};
  s->Serialize(&reader);
}

}  // namespace eaae::json_fields
