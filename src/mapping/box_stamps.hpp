#pragma once
// One byte for each voxel of a box of the grid (a frame's rays' box), for marking the voxels
// seen in a round: a voxel is marked when its byte equals the round's mark. The box moves
// between rounds at no cost: bytes left from earlier rounds hold other marks. The user clears
// the bytes (Clear) before its marks repeat. The box's edges are padded to powers of two, so
// that a box index turns back into grid coordinates by shifts.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "eaae/mapping/grid.hpp"

namespace eaae {

class BoxStamps {
 public:
  /// Covers the grid coordinates lo..hi (inclusive, non-empty).
  void Cover(const Index3& lo, const Index3& hi) {
    lo_ = lo;
    dims_ = hi - lo + Index3::Ones();
    bits_x_ = Log2Ceil(dims_.x());
    bits_xy_ = bits_x_ + Log2Ceil(dims_.y());
    const size_t n = static_cast<size_t>(dims_.z()) << bits_xy_;
    // Walkers keep box indices in 32 bits.
    if (n > (size_t{1} << 32)) throw std::length_error("a frame's box exceeds 2^32 voxels");
    if (n > stamp_.size()) stamp_.resize(n, 0);
  }
  void Clear() { std::fill(stamp_.begin(), stamp_.end(), std::uint8_t{0}); }
  bool Contains(const Index3& c) const {
    const Index3 r = c - lo_;
    return (r.array() >= 0).all() && (r.array() < dims_.array()).all();
  }
  /// Index of grid coordinate c (inside the box) in the box.
  std::int64_t Index(const Index3& c) const {
    return (static_cast<std::int64_t>(c.z() - lo_.z()) << bits_xy_) |
           (static_cast<std::int64_t>(c.y() - lo_.y()) << bits_x_) | (c.x() - lo_.x());
  }
  /// Grid coordinate of a box index.
  Index3 Coord(std::int64_t w) const {
    const auto mask_x = (std::int64_t{1} << bits_x_) - 1;
    const auto mask_y = (std::int64_t{1} << (bits_xy_ - bits_x_)) - 1;
    return lo_ + Index3(static_cast<int>(w & mask_x), static_cast<int>((w >> bits_x_) & mask_y),
                        static_cast<int>(w >> bits_xy_));
  }
  std::uint8_t& operator[](std::int64_t w) { return stamp_[static_cast<size_t>(w)]; }
  /// The stamps and the box by value, for hot loops: a local copy stays in registers, where
  /// the stamps' byte stores would make the compiler reload members.
  struct View {
    std::uint8_t* stamps;
    Index3 lo;
    int bits_x, bits_xy;
    std::int64_t Index(const Index3& c) const { return Index(c.x(), c.y(), c.z()); }
    /// The same from plain ints, for loops where an Index3 temporary would go through memory.
    std::int64_t Index(int x, int y, int z) const {
      return (static_cast<std::int64_t>(z - lo.z()) << bits_xy) |
             (static_cast<std::int64_t>(y - lo.y()) << bits_x) | (x - lo.x());
    }
  };
  View view() { return View{stamp_.data(), lo_, bits_x_, bits_xy_}; }
  const Index3& lo() const { return lo_; }
  const Index3& dims() const { return dims_; }
  std::int64_t stride_y() const { return std::int64_t{1} << bits_x_; }
  std::int64_t stride_z() const { return std::int64_t{1} << bits_xy_; }
  size_t bytes() const { return stamp_.size(); }

 private:
  static int Log2Ceil(int n) {
    int b = 0;
    while ((1 << b) < n) ++b;
    return b;
  }
  Index3 lo_{Index3::Zero()}, dims_{Index3::Zero()};
  int bits_x_{0}, bits_xy_{0};
  std::vector<std::uint8_t> stamp_;
};

}  // namespace eaae
