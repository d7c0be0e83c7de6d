#include "eaae/dynamics/turbulence.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

constexpr double kFeetPerMetre = 1.0 / 0.3048;
constexpr double kMinHeight_ft = 10.0;  // the low-altitude form's range
constexpr double kMaxHeight_ft = 1000.0;
constexpr double kSqrt3 = 1.7320508075688772;

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;

// The stationary covariance of the two lags in series, each state scaled to it.
const Mat2& ChainCovariance() {
  static const Mat2 kP = (Mat2() << 2.0, 1.0, 1.0, 1.0).finished();
  return kP;
}

// One exact step of h of T x1' = -x1 + n, T x2' = -x2 + x1 (normalised states).
Vec2 StepChain(const Vec2& x, double a, double h_over_t, RandomStream& rng) {
  Mat2 phi;
  phi << a, 0.0, a * h_over_t, a;
  const Mat2& P = ChainCovariance();
  const Mat2 q = P - phi * P * phi.transpose();  // exact for a stationary process
  const double l11 = std::sqrt(std::max(0.0, q(0, 0)));
  const double l21 = l11 > 0.0 ? q(1, 0) / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, q(1, 1) - l21 * l21));
  const double n1 = rng.Normal(0.0, 1.0), n2 = rng.Normal(0.0, 1.0);
  return phi * x + Vec2(l11 * n1, l21 * n1 + l22 * n2);
}

// The Dryden lateral form's output, sigma (1 + sqrt(3) T s) / (1 + T s)^2, from the chain.
double ChainOutput(const Vec2& x, double sigma) {
  return 0.5 * sigma * (kSqrt3 * x[0] + (1.0 - kSqrt3) * x[1]);
}

}  // namespace

DrydenScales MilF8785cLowAltitude(double height_m, double wind_20ft_mps) {
  const double h = std::clamp(height_m * kFeetPerMetre, kMinHeight_ft, kMaxHeight_ft);
  const double d = 0.177 + 0.000823 * h;
  DrydenScales s;
  const double l_uv_ft = h / std::pow(d, 1.2);
  s.length_m = Vec3(l_uv_ft, l_uv_ft, h) / kFeetPerMetre;
  const double sigma_w = 0.1 * wind_20ft_mps;
  const double sigma_uv = sigma_w / std::pow(d, 0.4);
  s.sigma_mps = Vec3(sigma_uv, sigma_uv, sigma_w);
  return s;
}

DrydenTurbulence::DrydenTurbulence(double wind_20ft_mps, const Vec3& sigma_mps,
                                   double min_airspeed_mps, double step_s, std::uint64_t seed)
    : wind_20ft_mps_(wind_20ft_mps),
      sigma_mps_(sigma_mps),
      min_airspeed_mps_(min_airspeed_mps),
      step_s_(step_s),
      rng_(seed, "turbulence") {
  Require(wind_20ft_mps >= 0.0, "plant.turbulence wind at 20 ft", wind_20ft_mps, ">= 0");
  Require(min_airspeed_mps > 0.0, "plant.turbulence_min_airspeed_mps", min_airspeed_mps, "> 0");
  Require(step_s > 0.0, "plant.turbulence_step_s", step_s, "> 0");
  // Stationary from the start: each state drawn from its stationary distribution.
  const Eigen::LLT<Mat2> chol(ChainCovariance());
  u_ = rng_.Normal(0.0, 1.0);
  v_ = chol.matrixL() * Vec2(rng_.Normal(0.0, 1.0), rng_.Normal(0.0, 1.0));
  w_ = chol.matrixL() * Vec2(rng_.Normal(0.0, 1.0), rng_.Normal(0.0, 1.0));
}

DrydenScales DrydenTurbulence::Scales(double height_m) const {
  DrydenScales s = MilF8785cLowAltitude(height_m, wind_20ft_mps_);
  if ((sigma_mps_.array() > 0.0).any()) s.sigma_mps = sigma_mps_;
  return s;
}

Vec3 DrydenTurbulence::At(double t_s, double height_m, const Vec3& airspeed_W) {
  if (!started_) {
    started_ = true;
    next_s_ = t_s;
  }
  while (t_s >= next_s_) {
    Draw(height_m, airspeed_W);
    next_s_ += step_s_;
  }
  return gust_W_;
}

void DrydenTurbulence::Draw(double height_m, const Vec3& airspeed_W) {
  const DrydenScales s = Scales(height_m);
  const double speed = std::max(airspeed_W.norm(), min_airspeed_mps_);
  const Vec3 T = s.length_m / speed;  // each component's time constant, s
  const double au = std::exp(-step_s_ / T.x());
  u_ = au * u_ + std::sqrt(1.0 - au * au) * rng_.Normal(0.0, 1.0);
  v_ = StepChain(v_, std::exp(-step_s_ / T.y()), step_s_ / T.y(), rng_);
  w_ = StepChain(w_, std::exp(-step_s_ / T.z()), step_s_ / T.z(), rng_);
  // u along the horizontal airspeed (world x when hovering in still air), v across it.
  Vec3 along(airspeed_W.x(), airspeed_W.y(), 0.0);
  along = along.norm() > 1e-6 ? along.normalized() : Vec3::UnitX();
  const Vec3 across = Vec3::UnitZ().cross(along);
  gust_W_ = along * (s.sigma_mps.x() * u_) + across * ChainOutput(v_, s.sigma_mps.y()) +
            Vec3::UnitZ() * ChainOutput(w_, s.sigma_mps.z());
}

}  // namespace eaae
