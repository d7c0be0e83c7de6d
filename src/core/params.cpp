#include "eaae/core/params.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace eaae {
namespace {

std::string Number(double v) { return fmt::format("{}", v); }

}  // namespace

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string s;
  if (has_lo && has_hi) {
    s = fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", Number(lo), Number(hi),
                    hi_open ? ")" : "]");
  } else if (has_lo) {
    s = (lo_open ? "> " : ">= ") + Number(lo);
  } else if (has_hi) {
    s = (hi_open ? "< " : "<= ") + Number(hi);
  } else {
    s = "finite";
  }
  if (note != nullptr) s += std::string(" ") + note;
  return s;
}

Range Finite() { return Range{}; }
Range Gt(double lo) { return Range{lo, Range{}.hi, true, false}; }
Range Ge(double lo) { return Range{lo, Range{}.hi, false, false}; }
Range Le(double hi) { return Range{Range{}.lo, hi, false, false}; }
Range Closed(double lo, double hi) { return Range{lo, hi, false, false}; }
Range OpenClosed(double lo, double hi) { return Range{lo, hi, true, false}; }
Range ClosedOpen(double lo, double hi) { return Range{lo, hi, false, true}; }
Range Open(double lo, double hi) { return Range{lo, hi, true, true}; }
Range Noted(Range r, const char* note) {
  r.note = note;
  return r;
}

std::string JoinKey(const std::string& prefix, const char* name) {
  return prefix.empty() ? std::string(name) : prefix + "." + name;
}

void ValidateArchive::Check(const char* name, double value, const Range& range) const {
  Require(range.Contains(value), JoinKey(prefix_, name), value, range.Describe());
}

void ValidateArchive::Visit(const Param<Vec3>& p) {
  for (int i = 0; i < 3; ++i) {
    Check(fmt::format("{}[{}]", p.name, i).c_str(), (*p.value)[i], p.range);
  }
}

void ValidateArchive::Visit(const Param<Vec4>& p) {
  for (int i = 0; i < 4; ++i) {
    Check(fmt::format("{}[{}]", p.name, i).c_str(), (*p.value)[i], p.range);
  }
}

void ValidateArchive::Visit(const Param<std::array<Vec3, 4>>& p) {
  for (size_t i = 0; i < p.value->size(); ++i) {
    for (int j = 0; j < 3; ++j) {
      Check(fmt::format("{}[{}][{}]", p.name, i, j).c_str(), (*p.value)[i][j], p.range);
    }
  }
}

void ValidateArchive::Visit(const NameParam& p) {
  const std::vector<std::string> names = p.names();
  if (std::find(names.begin(), names.end(), *p.value) == names.end()) {
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    throw ParameterError(fmt::format("{} '{}' is unknown ({})", JoinKey(prefix_, p.name),
                                     p.value->substr(0, 40), all));
  }
}

}  // namespace eaae
