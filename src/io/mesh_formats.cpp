// eaae's own readers of STL, OBJ and PLY. Each reads the bytes once, front to back, and checks
// every count against the bytes left before it allocates: time and memory are bounded by the
// file's size, whatever it claims.
#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

#include "eaae/core/error.hpp"
#include "eaae/io/mesh_io.hpp"

namespace eaae::io {
namespace {

using Tri = Eigen::Vector3i;

constexpr std::size_t kShownChars = 32;  // of a bad token, in a message
constexpr std::size_t kStlHeaderBytes = 80;
constexpr std::size_t kStlCountBytes = 4;
constexpr std::size_t kStlPreambleBytes = kStlHeaderBytes + kStlCountBytes;
constexpr std::size_t kStlNormalBytes = 12;
constexpr std::size_t kStlTriangleBytes = 50;  // normal, three vertices, attribute
// The fewest bytes an ascii PLY value takes: one digit and its separator.
constexpr std::uint64_t kMinAsciiPlyValueBytes = 2;

// A token as a message shows it: short, printable.
std::string Shown(std::string_view token) {
  std::string s(token.substr(0, kShownChars));
  for (char& c : s) {
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  }
  return token.size() > kShownChars ? s + "..." : s;
}

bool Same(std::string_view a, std::string_view b) {
  if (a == b) return true;  // as writers almost always write them
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool ToDouble(std::string_view t, double* v) {
  // from_chars takes no '+', which writers put before exponents' mantissas too.
  if (t.size() > 1 && t.front() == '+' && t[1] != '-') t.remove_prefix(1);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), *v);
  return ec == std::errc() && end == t.data() + t.size() && !t.empty();
}

bool ToInt(std::string_view t, std::int64_t* v) {
  if (t.size() > 1 && t.front() == '+' && t[1] != '-') t.remove_prefix(1);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), *v);
  return ec == std::errc() && end == t.data() + t.size() && !t.empty();
}

// Whitespace-separated tokens with the line each is on.
class Tokens {
 public:
  explicit Tokens(std::string_view text, std::size_t from = 0, int line = 1)
      : s_(text), pos_(from), line_(line) {}

  // The next token, on this line only or on any.
  bool Next(std::string_view* token, bool this_line_only = false) {
    const int from_line = line_;
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '\n') {
        if (this_line_only) return false;
        ++line_;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '\v' && c != '\f') {
        break;
      }
      ++pos_;
    }
    if (pos_ >= s_.size()) {
      line_ = from_line;  // a message about the end names the last line
      return false;
    }
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !IsSpace(s_[pos_])) ++pos_;
    *token = s_.substr(start, pos_ - start);
    return true;
  }
  // Past the end of this line.
  void SkipLine() {
    const std::size_t nl = s_.find('\n', pos_);
    if (nl == std::string_view::npos) {
      pos_ = s_.size();
      return;
    }
    pos_ = nl + 1;
    ++line_;
  }
  bool AtEnd() const { return pos_ >= s_.size(); }
  int line() const { return line_; }

 private:
  static bool IsSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  }
  std::string_view s_;
  std::size_t pos_;
  int line_;
};

// Identical positions share one vertex, as STL repeats each at every triangle that has it.
class Welder {
 public:
  explicit Welder(std::vector<Vec3>* vertices) : v_(vertices) { Grow(kFirstSlots); }

  int Add(const Vec3& p) {
    // +0.0 makes -0 and 0 one key.
    const Vec3 q = p + Vec3::Zero();
    std::size_t i = Hash(q) & (slots_.size() - 1);
    std::size_t probes = 0;
    while (slots_[i] >= 0 && probes < kMaxProbes) {
      if ((*v_)[static_cast<std::size_t>(slots_[i])] == q) return slots_[i];
      i = (i + 1) & (slots_.size() - 1);
      ++probes;
    }
    const int index = static_cast<int>(v_->size());
    v_->push_back(q);
    // Past kMaxProbes (positions made to collide) the vertex stays unshared: time stays linear.
    if (slots_[i] < 0) slots_[i] = index;
    if (v_->size() * kLoadDenominator > slots_.size()) Grow(2 * slots_.size());
    return index;
  }

 private:
  static constexpr std::size_t kFirstSlots = 1024;    // a power of two
  static constexpr std::size_t kLoadDenominator = 2;  // at most half the slots full
  static constexpr std::size_t kMaxProbes = 64;       // for one position

  static std::size_t Hash(const Vec3& p) {
    std::uint64_t h = 0;
    for (int k = 0; k < 3; ++k) {
      // splitmix64's finaliser over each coordinate's bits.
      std::uint64_t x = std::bit_cast<std::uint64_t>(p[k]) + h + 0x9e3779b97f4a7c15ULL;
      x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
      x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
      h = x ^ (x >> 31);
    }
    return static_cast<std::size_t>(h);
  }
  void Grow(std::size_t slots) {
    slots_.assign(slots, -1);
    for (std::size_t k = 0; k < v_->size(); ++k) {
      std::size_t i = Hash((*v_)[k]) & (slots - 1);
      for (std::size_t probes = 0; slots_[i] >= 0 && probes < kMaxProbes; ++probes) {
        i = (i + 1) & (slots - 1);
      }
      if (slots_[i] < 0) slots_[i] = static_cast<int>(k);
    }
  }

  std::vector<Vec3>* v_;
  std::vector<int> slots_;
};

// What every reader collects, with the checks all share.
class Builder {
 public:
  explicit Builder(const std::string& file) : file_(file) { mesh_.source = file; }

  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw InputError(file_, line, message);
  }
  void CheckVertex(const Vec3& p, int line) const {
    if (!p.allFinite()) {
      Fail(line, fmt::format("vertex {} is not finite ({}, {}, {})", mesh_.vertices_W.size(), p.x(),
                             p.y(), p.z()));
    }
  }
  void AddVertex(const Vec3& p, int line) {
    CheckVertex(p, line);
    if (mesh_.vertices_W.size() >= kMaxMeshVertices) {
      Fail(line, fmt::format("holds more than {} vertices", kMaxMeshVertices));
    }
    mesh_.vertices_W.push_back(p);
  }
  void AddTriangle(int a, int b, int c, int line) {
    if (mesh_.triangles.size() >= kMaxWorldTriangles) {
      Fail(line, fmt::format("holds more than {} triangles", kMaxWorldTriangles));
    }
    mesh_.triangles.emplace_back(a, b, c);
  }
  std::vector<Vec3>& vertices() { return mesh_.vertices_W; }
  std::vector<Tri>& triangles() { return mesh_.triangles; }
  TriangleMesh Done(int line) {
    if (mesh_.triangles.empty()) Fail(line, "the mesh holds no triangle");
    return std::move(mesh_);
  }

 private:
  const std::string& file_;
  TriangleMesh mesh_;
};

// ---- STL ----

template <typename T>
T LittleEndian(const char* p) {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b.begin(), b.end());
  return std::bit_cast<T>(b);
}

TriangleMesh ReadBinaryStl(std::string_view s, const std::string& file, std::uint32_t count) {
  Builder out(file);
  if (count > kMaxWorldTriangles) {
    out.Fail(0, fmt::format("holds {} triangles, more than {}", count, kMaxWorldTriangles));
  }
  // The caller checked the size: 84 + 50 count bytes.
  out.triangles().reserve(count);
  Welder welder(&out.vertices());
  const char* p = s.data() + kStlPreambleBytes;
  for (std::uint32_t t = 0; t < count; ++t, p += kStlTriangleBytes) {
    int index[3];
    for (int v = 0; v < 3; ++v) {
      const char* q = p + kStlNormalBytes + 3 * sizeof(float) * static_cast<std::size_t>(v);
      const Vec3 x(LittleEndian<float>(q), LittleEndian<float>(q + sizeof(float)),
                   LittleEndian<float>(q + 2 * sizeof(float)));
      if (!x.allFinite()) {
        out.Fail(0, fmt::format("triangle {} vertex {} is not finite ({}, {}, {})", t, v, x.x(),
                                x.y(), x.z()));
      }
      index[v] = welder.Add(x);
    }
    out.AddTriangle(index[0], index[1], index[2], 0);
  }
  return out.Done(0);
}

TriangleMesh ReadAsciiStl(std::string_view s, const std::string& file) {
  Builder out(file);
  Welder welder(&out.vertices());
  Tokens t(s);
  std::string_view tok;
  auto expect = [&](std::string_view word) {
    if (!t.Next(&tok)) out.Fail(t.line(), fmt::format("ends where '{}' should be", word));
    if (!Same(tok, word)) {
      out.Fail(t.line(), fmt::format("'{}' where '{}' should be", Shown(tok), word));
    }
  };
  auto number = [&](const char* what) {
    double v = 0.0;
    if (!t.Next(&tok, true)) out.Fail(t.line(), fmt::format("a {} lacks a number", what));
    if (!ToDouble(tok, &v)) {
      out.Fail(t.line(), fmt::format("'{}' in a {} is not a number", Shown(tok), what));
    }
    return v;
  };
  expect("solid");
  t.SkipLine();  // the solid's name
  for (;;) {
    if (!t.Next(&tok)) out.Fail(t.line(), "ends before 'endsolid'");
    if (Same(tok, "endsolid")) {
      t.SkipLine();
      if (!t.Next(&tok)) break;  // a file may hold several solids
      if (!Same(tok, "solid")) {
        out.Fail(t.line(), fmt::format("'{}' after 'endsolid'", Shown(tok)));
      }
      t.SkipLine();
      continue;
    }
    if (!Same(tok, "facet")) {
      out.Fail(t.line(), fmt::format("'{}' where 'facet' or 'endsolid' should be", Shown(tok)));
    }
    expect("normal");
    for (int k = 0; k < 3; ++k) (void)number("normal");
    expect("outer");
    expect("loop");
    // A loop of more than three vertices is a polygon: a fan of triangles.
    int n = 0, first = 0, previous = 0;
    const int facet_line = t.line();
    bool more = false;
    while ((more = t.Next(&tok)) && Same(tok, "vertex")) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = number("vertex");
      out.CheckVertex(p, t.line());
      const int index = welder.Add(p);
      if (n == 0) first = index;
      if (n >= 2) out.AddTriangle(first, previous, index, t.line());
      previous = index;
      ++n;
    }
    if (!more) out.Fail(t.line(), "ends inside a facet");
    if (!Same(tok, "endloop")) {
      out.Fail(t.line(), fmt::format("'{}' where 'vertex' or 'endloop' should be", Shown(tok)));
    }
    if (n < 3) out.Fail(facet_line, fmt::format("a facet of {} vertices", n));
    expect("endfacet");
  }
  return out.Done(t.line());
}

TriangleMesh ReadStl(std::string_view s, const std::string& file) {
  if (s.empty()) throw InputError(file, 0, "the file is empty");
  // Binary when its size is what its count says (a binary header may begin with "solid" too).
  if (s.size() >= kStlPreambleBytes) {
    const auto count = LittleEndian<std::uint32_t>(s.data() + kStlHeaderBytes);
    const std::uint64_t want = kStlPreambleBytes + std::uint64_t{kStlTriangleBytes} * count;
    if (s.size() == want) return ReadBinaryStl(s, file, count);
    const std::size_t text = s.find_first_not_of(" \t\r\n");
    if (text == std::string_view::npos || !Same(s.substr(text, 5), "solid")) {
      throw InputError(file, 0,
                       fmt::format("a binary STL whose header counts {} triangles ({} bytes) is "
                                   "{} bytes long (truncated or not an STL)",
                                   count, want, s.size()));
    }
  }
  return ReadAsciiStl(s, file);
}

// ---- OBJ ----

TriangleMesh ReadObj(std::string_view s, const std::string& file) {
  Builder out(file);
  Tokens t(s);
  std::string_view tok;
  std::vector<int> face;
  while (!t.AtEnd()) {
    if (!t.Next(&tok, true)) {
      t.SkipLine();
      continue;
    }
    const int line = t.line();
    if (tok == "v") {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        if (!t.Next(&tok, true)) out.Fail(line, "a vertex has fewer than 3 coordinates");
        if (!ToDouble(tok, &p[k])) {
          out.Fail(line, fmt::format("vertex coordinate '{}' is not a number", Shown(tok)));
        }
      }
      out.AddVertex(p, line);  // a w or colour after x y z is not needed
    } else if (tok == "f") {
      face.clear();
      const auto n = static_cast<std::int64_t>(out.vertices().size());
      while (t.Next(&tok, true)) {
        // v, v/vt, v/vt/vn or v//vn; negative counts back from the last vertex read.
        const std::string_view v = tok.substr(0, tok.find('/'));
        std::int64_t i = 0;
        if (!ToInt(v, &i)) {
          out.Fail(line, fmt::format("face vertex '{}' is not an index", Shown(tok)));
        }
        const std::int64_t index = i < 0 ? n + i : i - 1;
        if (i == 0 || index < 0 || index >= n) {
          out.Fail(line, fmt::format("face indexes vertex {} of {}", i, n));
        }
        face.push_back(static_cast<int>(index));
      }
      if (face.size() < 3) out.Fail(line, fmt::format("a face of {} vertices", face.size()));
      for (std::size_t k = 2; k < face.size(); ++k) {
        out.AddTriangle(face[0], face[k - 1], face[k], line);
      }
    }
    t.SkipLine();  // the rest of the line; other statements are not needed
  }
  return out.Done(t.line());
}

// ---- PLY ----

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> PlyTypeNamed(std::string_view n) {
  static constexpr std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [name, type] : kNames) {
    if (n == name) return type;
  }
  return std::nullopt;
}

std::size_t PlySize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool PlyIsInteger(PlyType t) { return t != PlyType::kFloat32 && t != PlyType::kFloat64; }

struct PlyProperty {
  std::string name;
  PlyType type{PlyType::kFloat32};    ///< of a list: its items'
  std::optional<PlyType> count_type;  ///< set for a list
};

struct PlyElement {
  std::string name;
  std::uint64_t count{0};
  int line{0};
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { kAscii, kLittle, kBig };

// Values of the body, ascii or binary, with where they are for messages.
class PlyValues {
 public:
  PlyValues(std::string_view s, std::size_t from, int line, PlyEncoding e, const Builder& out)
      : s_(s), pos_(from), encoding_(e), tokens_(s, from, line), out_(out) {}

  double Real(PlyType t, const char* what) {
    if (encoding_ == PlyEncoding::kAscii) {
      std::string_view tok = Token(what);
      double v = 0.0;
      if (PlyIsInteger(t)) {
        std::int64_t i = 0;
        if (!ToInt(tok, &i))
          out_.Fail(line(), fmt::format("{} '{}' is not an integer", what, Shown(tok)));
        return static_cast<double>(i);
      }
      if (!ToDouble(tok, &v))
        out_.Fail(line(), fmt::format("{} '{}' is not a number", what, Shown(tok)));
      return v;
    }
    return Binary(t, what);
  }
  std::int64_t Integer(PlyType t, const char* what) {
    if (encoding_ == PlyEncoding::kAscii) {
      std::string_view tok = Token(what);
      std::int64_t i = 0;
      if (!ToInt(tok, &i))
        out_.Fail(line(), fmt::format("{} '{}' is not an integer", what, Shown(tok)));
      return i;
    }
    return static_cast<std::int64_t>(Binary(t, what));
  }
  // Past n values of type t (a list's items).
  void Skip(std::uint64_t n, PlyType t, const char* what) {
    if (encoding_ == PlyEncoding::kAscii) {
      for (std::uint64_t k = 0; k < n; ++k) (void)Token(what);
      return;
    }
    if (n > (s_.size() - pos_) / PlySize(t)) Truncated(what);
    pos_ += static_cast<std::size_t>(n) * PlySize(t);
  }
  // The line for an ascii body; 0 for a binary one (whose messages give the byte).
  int line() const { return encoding_ == PlyEncoding::kAscii ? tokens_.line() : 0; }
  std::size_t byte() const { return pos_; }
  // The bytes of a list of n items of type t are all there (binary) or may be (ascii).
  bool Holds(std::uint64_t n, PlyType t) const {
    if (encoding_ == PlyEncoding::kAscii) return true;  // each token is read and checked
    return n <= (s_.size() - pos_) / PlySize(t);
  }

 private:
  [[noreturn]] void Truncated(const char* what) const {
    out_.Fail(line(), encoding_ == PlyEncoding::kAscii
                          ? fmt::format("ends before {} (truncated)", what)
                          : fmt::format("ends at byte {} before {} (truncated)", pos_, what));
  }
  std::string_view Token(const char* what) {
    std::string_view tok;
    if (!tokens_.Next(&tok)) Truncated(what);
    return tok;
  }
  template <typename T>
  T Load() {
    std::array<char, sizeof(T)> b;
    std::memcpy(b.data(), s_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    const bool big = encoding_ == PlyEncoding::kBig;
    if (big != (std::endian::native == std::endian::big)) std::reverse(b.begin(), b.end());
    return std::bit_cast<T>(b);
  }
  double Binary(PlyType t, const char* what) {
    if (PlySize(t) > s_.size() - pos_) Truncated(what);
    switch (t) {
      case PlyType::kInt8:
        return Load<std::int8_t>();
      case PlyType::kUint8:
        return Load<std::uint8_t>();
      case PlyType::kInt16:
        return Load<std::int16_t>();
      case PlyType::kUint16:
        return Load<std::uint16_t>();
      case PlyType::kInt32:
        return Load<std::int32_t>();
      case PlyType::kUint32:
        return Load<std::uint32_t>();
      case PlyType::kFloat32:
        return Load<float>();
      case PlyType::kFloat64:
        return Load<double>();
    }
    return 0.0;
  }

  std::string_view s_;
  std::size_t pos_;
  PlyEncoding encoding_;
  Tokens tokens_;
  const Builder& out_;
};

struct PlyHeader {
  PlyEncoding encoding{PlyEncoding::kAscii};
  std::vector<PlyElement> elements;
  std::size_t body{0};  ///< the byte after end_header's line
  int body_line{0};
};

PlyHeader ReadPlyHeader(std::string_view s, const Builder& out) {
  PlyHeader h;
  bool format = false;
  std::size_t pos = 0;
  for (int line = 1;; ++line) {
    if (pos >= s.size()) out.Fail(line - 1, "ends before 'end_header'");
    const std::size_t nl = std::min(s.find('\n', pos), s.size());
    std::vector<std::string_view> w;
    Tokens t(s.substr(0, nl), pos, line);
    for (std::string_view tok; t.Next(&tok, true);) w.push_back(tok);
    pos = nl + 1;
    if (line == 1) {
      if (w.size() != 1 || w[0] != "ply") out.Fail(line, "does not begin with 'ply'");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (!format) out.Fail(line, "has no 'format' line");
      h.body = std::min(pos, s.size());
      h.body_line = line + 1;
      return h;
    }
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") out.Fail(line, "format is not 'format ENCODING 1.0'");
      if (w[1] == "ascii") {
        h.encoding = PlyEncoding::kAscii;
      } else if (w[1] == "binary_little_endian") {
        h.encoding = PlyEncoding::kLittle;
      } else if (w[1] == "binary_big_endian") {
        h.encoding = PlyEncoding::kBig;
      } else {
        out.Fail(line, fmt::format("unknown format '{}'", Shown(w[1])));
      }
      format = true;
    } else if (w[0] == "element") {
      PlyElement e;
      std::int64_t count = 0;
      if (w.size() != 3 || !ToInt(w[2], &count) || count < 0) {
        out.Fail(line, "element is not 'element NAME COUNT'");
      }
      e.name = std::string(w[1]);
      e.count = static_cast<std::uint64_t>(count);
      e.line = line;
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) out.Fail(line, "a property before any element");
      PlyProperty p;
      const bool list = w.size() == 5 && w[1] == "list";
      const std::optional<PlyType> type = PlyTypeNamed(w.size() >= 2 ? w[w.size() - 2] : "");
      if ((w.size() != 3 && !list) || !type) {
        out.Fail(line, "property is not 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
      }
      p.type = *type;
      p.name = std::string(w.back());
      if (list) {
        p.count_type = PlyTypeNamed(w[2]);
        if (!p.count_type || !PlyIsInteger(*p.count_type)) {
          out.Fail(line, fmt::format("list count type '{}' is not an integer type", Shown(w[2])));
        }
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      out.Fail(line, fmt::format("unknown header line '{}'", Shown(w[0])));
    }
  }
}

// Every element's items take at least this many bytes of the body.
void CheckPlySizes(const PlyHeader& h, std::size_t body_bytes, const Builder& out) {
  const bool ascii = h.encoding == PlyEncoding::kAscii;
  // An ascii body's last value needs no separator after it.
  std::uint64_t left = body_bytes + (ascii ? 1 : 0);
  for (const PlyElement& e : h.elements) {
    std::uint64_t item = 0;
    for (const PlyProperty& p : e.properties) {
      item += ascii ? kMinAsciiPlyValueBytes : PlySize(p.count_type.value_or(p.type));
    }
    if (item == 0) continue;  // no property: nothing in the body
    if (e.count > left / item) {
      out.Fail(e.line, fmt::format("element '{}' claims {} items, more than the {} bytes after "
                                   "the header can hold",
                                   Shown(e.name), e.count, body_bytes));
    }
    left -= e.count * item;
  }
}

// The vertices the header declares, each vertex element checked for x, y and z: the count
// bounds every face's index.
std::uint64_t PlyVertexCount(const PlyHeader& h, const Builder& out) {
  std::uint64_t vertices = 0;
  for (const PlyElement& e : h.elements) {
    if (e.name != "vertex") continue;
    for (const char* axis : {"x", "y", "z"}) {
      if (std::none_of(e.properties.begin(), e.properties.end(),
                       [&](const PlyProperty& p) { return p.name == axis && !p.count_type; })) {
        out.Fail(e.line, fmt::format("element vertex has no property {}", axis));
      }
    }
    if (e.count > kMaxMeshVertices - vertices) {
      out.Fail(e.line, fmt::format("holds more than {} vertices", kMaxMeshVertices));
    }
    vertices += e.count;
  }
  return vertices;
}

TriangleMesh ReadPly(std::string_view s, const std::string& file) {
  Builder out(file);
  if (s.empty()) out.Fail(0, "the file is empty");
  const PlyHeader h = ReadPlyHeader(s, out);
  CheckPlySizes(h, s.size() - h.body, out);
  const std::uint64_t vertices = PlyVertexCount(h, out);
  PlyValues in(s, h.body, h.body_line, h.encoding, out);
  std::vector<std::int64_t> face;
  for (const PlyElement& e : h.elements) {
    if (e.properties.empty()) continue;
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    if (is_vertex) out.vertices().reserve(out.vertices().size() + e.count);
    if (is_face) {
      out.triangles().reserve(std::min<std::uint64_t>(e.count, kMaxWorldTriangles));
      if (std::none_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) {
            return p.count_type && (p.name == "vertex_indices" || p.name == "vertex_index");
          })) {
        out.Fail(e.line, "element face has no list property vertex_indices");
      }
    }
    for (std::uint64_t k = 0; k < e.count; ++k) {
      Vec3 p = Vec3::Zero();
      for (const PlyProperty& prop : e.properties) {
        if (!prop.count_type) {
          const int axis = !is_vertex         ? -1
                           : prop.name == "x" ? 0
                           : prop.name == "y" ? 1
                           : prop.name == "z" ? 2
                                              : -1;
          if (axis >= 0) {
            p[axis] = in.Real(prop.type, "a vertex coordinate");
          } else {
            in.Skip(1, prop.type, "a property value");
          }
          continue;
        }
        const std::int64_t n = in.Integer(*prop.count_type, "a list's count");
        if (n < 0) out.Fail(in.line(), fmt::format("a list of {} items", n));
        const bool indices =
            is_face && (prop.name == "vertex_indices" || prop.name == "vertex_index");
        if (!indices) {
          in.Skip(static_cast<std::uint64_t>(n), prop.type, "a list's items");
          continue;
        }
        if (!PlyIsInteger(prop.type)) {
          out.Fail(e.line, "the face's vertex indices are not of an integer type");
        }
        if (!in.Holds(static_cast<std::uint64_t>(n), prop.type)) {
          out.Fail(0, fmt::format("face {} lists {} vertices, more than the file holds at byte {}",
                                  k, n, in.byte()));
        }
        face.clear();
        for (std::int64_t j = 0; j < n; ++j) {
          const std::int64_t v = in.Integer(prop.type, "a face's vertex index");
          if (v < 0 || static_cast<std::uint64_t>(v) >= vertices) {
            out.Fail(in.line(), fmt::format("face {} indexes vertex {} of {}", k, v, vertices));
          }
          face.push_back(v);
        }
        // Points and lines are no obstacles; a polygon is a fan of triangles.
        for (std::size_t j = 2; j < face.size(); ++j) {
          out.AddTriangle(static_cast<int>(face[0]), static_cast<int>(face[j - 1]),
                          static_cast<int>(face[j]), in.line());
        }
      }
      if (is_vertex) out.AddVertex(p, in.line());
    }
  }
  return out.Done(in.line());
}

}  // namespace

TriangleMesh ParseMesh(std::string_view bytes, MeshFormat format, const std::string& file) {
  if (bytes.size() > kMaxMeshFileBytes) {
    throw InputError(file, 0,
                     fmt::format("is {} bytes, more than the {} a mesh file may be", bytes.size(),
                                 kMaxMeshFileBytes));
  }
  switch (format) {
    case MeshFormat::kStl:
      return ReadStl(bytes, file);
    case MeshFormat::kObj:
      return ReadObj(bytes, file);
    case MeshFormat::kPly:
      return ReadPly(bytes, file);
  }
  throw InputError(file, 0, "unknown mesh format");
}

}  // namespace eaae::io
