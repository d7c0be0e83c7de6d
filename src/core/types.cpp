#include "eaae/core/types.hpp"

#include <cmath>
#include <numbers>

namespace eaae {

double WrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

}  // namespace eaae
