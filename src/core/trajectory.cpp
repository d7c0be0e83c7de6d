#include "eaae/core/trajectory.hpp"

#include <fmt/format.h>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

constexpr int kCoeffs = PolynomialSegment::kMaxDegree + 1;

// k! / (k - d)!
constexpr double FallingFactorial(int k, int d) {
  double r = 1.0;
  for (int i = 0; i < d; ++i) r *= static_cast<double>(k - i);
  return r;
}

// kFalling[d][k] = k! / (k - d)!, for the derivatives Evaluate supports.
constexpr auto kFalling = [] {
  std::array<std::array<double, kCoeffs>, 5> t{};
  for (int d = 0; d < 5; ++d) {
    for (int k = d; k < kCoeffs; ++k) t[d][k] = FallingFactorial(k, d);
  }
  return t;
}();

// Row vector that maps coefficients to the d-th derivative at tau.
Eigen::Matrix<double, 1, kCoeffs> DerivativeRow(int d, double tau) {
  Eigen::Matrix<double, 1, kCoeffs> row = Eigen::Matrix<double, 1, kCoeffs>::Zero();
  for (int k = d; k < kCoeffs; ++k) row(k) = FallingFactorial(k, d) * std::pow(tau, k - d);
  return row;
}

// Unwraps an angle sequence so consecutive values differ by at most pi.
std::vector<double> Unwrap(std::span<const double> angles) {
  std::vector<double> out(angles.begin(), angles.end());
  for (size_t i = 1; i < out.size(); ++i) out[i] = out[i - 1] + WrapAngle(out[i] - out[i - 1]);
  return out;
}

}  // namespace

double PolynomialSegment::Evaluate(int row, int derivative, double tau_s) const {
  const auto& f = kFalling[derivative];
  double result = 0.0;
  for (int k = kMaxDegree; k >= derivative; --k) result = result * tau_s + coeffs(row, k) * f[k];
  return result;
}

Trajectory::Trajectory(std::vector<PolynomialSegment> segments, double t0_s)
    : segments_(std::move(segments)), t0_s_(t0_s) {
  Require(std::isfinite(t0_s), "trajectory.t0_s", t0_s, "finite");
  double end = 0.0;
  ends_s_.reserve(segments_.size());
  for (const auto& s : segments_) {
    Require(std::isfinite(s.duration_s) && s.duration_s > 0.0, "trajectory.segment.duration_s",
            s.duration_s, "finite and > 0");
    if (!s.coeffs.allFinite()) throw ParameterError("trajectory coefficients must be finite");
    end += s.duration_s;
    ends_s_.push_back(end);
  }
}

FlatState Trajectory::Sample(double t_s) const {
  FlatState out;
  out.t_s = t_s;
  if (segments_.empty()) return out;
  const double rel = t_s - t0_s_;
  size_t i = 0;
  double tau = 0.0;
  bool after_end = false;
  if (rel <= 0.0) {
    i = 0;
    tau = 0.0;
  } else if (rel >= ends_s_.back()) {
    i = segments_.size() - 1;
    tau = segments_[i].duration_s;
    after_end = rel > ends_s_.back();
  } else {
    i = static_cast<size_t>(std::upper_bound(ends_s_.begin(), ends_s_.end(), rel) -
                            ends_s_.begin());
    i = std::min(i, segments_.size() - 1);
    tau = rel - (i == 0 ? 0.0 : ends_s_[i - 1]);
  }
  const PolynomialSegment& s = segments_[i];
  for (int r = 0; r < 3; ++r) {
    out.p_W[r] = s.Evaluate(r, 0, tau);
    if (!after_end) {
      out.v_W[r] = s.Evaluate(r, 1, tau);
      out.a_W[r] = s.Evaluate(r, 2, tau);
      out.j_W[r] = s.Evaluate(r, 3, tau);
    }
  }
  out.yaw_rad = s.Evaluate(3, 0, tau);
  if (!after_end) out.yaw_rate_radps = s.Evaluate(3, 1, tau);
  return out;
}

std::vector<FlatState> Trajectory::SampleUniform(double dt_s) const {
  Require(std::isfinite(dt_s) && dt_s > 0.0, "dt_s", dt_s, "> 0");
  std::vector<FlatState> out;
  if (segments_.empty()) return out;
  const auto n = static_cast<size_t>(std::floor(Duration() / dt_s + 1e-9));
  out.reserve(n + 2);
  for (size_t k = 0; k <= n; ++k) out.push_back(Sample(t0_s_ + static_cast<double>(k) * dt_s));
  if (EndTime() - out.back().t_s > 1e-9) out.push_back(Sample(EndTime()));
  return out;
}

double Trajectory::PathLength(double dt_s) const {
  double length = 0.0;
  const auto samples = SampleUniform(dt_s);
  for (size_t k = 1; k < samples.size(); ++k)
    length += (samples[k].p_W - samples[k - 1].p_W).norm();
  return length;
}

Trajectory Trajectory::Retimed(double t0_s) const { return Trajectory(segments_, t0_s); }

bool Trajectory::IsFinite() const {
  return std::all_of(segments_.begin(), segments_.end(),
                     [](const PolynomialSegment& s) { return s.coeffs.allFinite(); });
}

Trajectory Trajectory::Slice(double from_s, double to_s) const {
  const double a = std::max(from_s, t0_s_) - t0_s_, b = std::min(to_s, EndTime()) - t0_s_;
  std::vector<PolynomialSegment> out;
  if (segments_.empty() || !(b - a > 1e-6)) return Trajectory();
  double begin = 0.0;
  for (size_t i = 0; i < segments_.size(); ++i) {
    const double end = ends_s_[i];
    const double lo = std::max(a, begin), hi = std::min(b, end);
    if (hi - lo > 1e-9) {
      // p(tau) = sum c_k tau^k; the piece from shift = lo - begin is q(s) = p(s + shift).
      const double shift = lo - begin;
      PolynomialSegment q;
      q.duration_s = hi - lo;
      const auto& c = segments_[i].coeffs;
      for (int k = 0; k < kCoeffs; ++k) {
        double binom = 1.0;  // C(k, j), built up over j
        for (int j = 0; j <= k; ++j) {
          q.coeffs.col(j) += c.col(k) * binom * std::pow(shift, k - j);
          binom = binom * static_cast<double>(k - j) / static_cast<double>(j + 1);
        }
      }
      out.push_back(q);
    }
    begin = end;
  }
  return out.empty() ? Trajectory() : Trajectory(std::move(out), t0_s_ + a);
}

Trajectory Trajectory::FollowedBy(const Trajectory& next) const {
  if (empty()) return next;
  std::vector<PolynomialSegment> all = segments_;
  all.insert(all.end(), next.segments().begin(), next.segments().end());
  return Trajectory(std::move(all), t0_s_);
}

Trajectory TrajectoryFromSamples(std::span<const TrajectorySample> samples) {
  if (samples.size() < 2) {
    throw ParameterError(
        fmt::format("a trajectory needs at least 2 samples, got {}", samples.size()));
  }
  std::vector<double> yaws;
  yaws.reserve(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (!std::isfinite(s.t_s) || !s.p_W.allFinite() || !s.v_W.allFinite() || !s.a_W.allFinite() ||
        !std::isfinite(s.yaw_rad)) {
      throw ParameterError(fmt::format("trajectory sample {} has a non-finite value", i));
    }
    if (i > 0 && !(s.t_s > samples[i - 1].t_s)) {
      throw ParameterError(
          fmt::format("trajectory sample {}: time {} does not increase", i, s.t_s));
    }
    yaws.push_back(s.yaw_rad);
  }
  const std::vector<double> yaw = Unwrap(yaws);
  const size_t n = samples.size();
  std::vector<double> yaw_rate(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    yaw_rate[i] = (yaw[i + 1] - yaw[i - 1]) / (samples[i + 1].t_s - samples[i - 1].t_s);
  }

  std::vector<PolynomialSegment> segments(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const auto& s0 = samples[i];
    const auto& s1 = samples[i + 1];
    const double T = s1.t_s - s0.t_s;
    PolynomialSegment& seg = segments[i];
    seg.duration_s = T;
    // Quintic Hermite: solve the 3 upper coefficients from the end conditions.
    Eigen::Matrix3d A;
    A << std::pow(T, 3), std::pow(T, 4), std::pow(T, 5), 3 * T * T, 4 * std::pow(T, 3),
        5 * std::pow(T, 4), 6 * T, 12 * T * T, 20 * std::pow(T, 3);
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(A);
    for (int r = 0; r < 3; ++r) {
      const double p0 = s0.p_W[r], v0 = s0.v_W[r], a0 = s0.a_W[r];
      const Eigen::Vector3d b(s1.p_W[r] - (p0 + v0 * T + 0.5 * a0 * T * T),
                              s1.v_W[r] - (v0 + a0 * T), s1.a_W[r] - a0);
      const Eigen::Vector3d c = lu.solve(b);
      seg.coeffs(r, 0) = p0;
      seg.coeffs(r, 1) = v0;
      seg.coeffs(r, 2) = 0.5 * a0;
      seg.coeffs(r, 3) = c[0];
      seg.coeffs(r, 4) = c[1];
      seg.coeffs(r, 5) = c[2];
    }
    // Cubic Hermite yaw.
    const double y0 = yaw[i], y1 = yaw[i + 1], r0 = yaw_rate[i], r1 = yaw_rate[i + 1];
    seg.coeffs(3, 0) = y0;
    seg.coeffs(3, 1) = r0;
    seg.coeffs(3, 2) = (3 * (y1 - y0) / T - 2 * r0 - r1) / T;
    seg.coeffs(3, 3) = (2 * (y0 - y1) / T + r0 + r1) / (T * T);
  }
  return Trajectory(std::move(segments), samples.front().t_s);
}

Trajectory MinimumSnapThrough(std::span<const Vec3> waypoints_W, std::span<const double> yaws_rad,
                              std::span<const double> durations_s, const StartDerivatives& start) {
  const size_t m = waypoints_W.size();
  if (m < 2 || yaws_rad.size() != m || durations_s.size() + 1 != m) {
    throw ParameterError(fmt::format(
        "minimum snap needs >= 2 waypoints, as many yaws and one fewer durations (got {}, {}, {})",
        m, yaws_rad.size(), durations_s.size()));
  }
  for (double T : durations_s) Require(std::isfinite(T) && T > 0.0, "durations_s", T, "> 0");
  if (!start.v_W.allFinite() || !start.a_W.allFinite() || !start.j_W.allFinite() ||
      !std::isfinite(start.yaw_rate_radps)) {
    throw ParameterError("minimum snap start derivatives must be finite");
  }
  for (const Vec3& w : waypoints_W) {
    if (!w.allFinite()) throw ParameterError("minimum snap waypoints must be finite");
  }
  const std::vector<double> yaw = Unwrap(yaws_rad);
  const int N = static_cast<int>(m - 1);
  const int n = kCoeffs * N;
  // The minimum-snap spline with free interior derivatives is the degree-7 spline continuous to
  // the 6th derivative: 8N conditions fix the 8N coefficients, so one square solve gives it.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  int row = 0;
  for (int d = 0; d < 4; ++d) A.block(row++, 0, 1, kCoeffs) = DerivativeRow(d, 0.0);
  for (int j = 1; j < N; ++j) {
    const double T = durations_s[j - 1];
    A.block(row++, kCoeffs * (j - 1), 1, kCoeffs) = DerivativeRow(0, T);
    A.block(row++, kCoeffs * j, 1, kCoeffs) = DerivativeRow(0, 0.0);
    for (int d = 1; d <= 6; ++d) {
      A.block(row, kCoeffs * (j - 1), 1, kCoeffs) = DerivativeRow(d, T);
      A.block(row, kCoeffs * j, 1, kCoeffs) = -DerivativeRow(d, 0.0);
      ++row;
    }
  }
  for (int d = 0; d < 4; ++d) {
    A.block(row++, kCoeffs * (N - 1), 1, kCoeffs) = DerivativeRow(d, durations_s[N - 1]);
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  std::vector<PolynomialSegment> segments(N);
  for (int j = 0; j < N; ++j) segments[j].duration_s = durations_s[j];
  for (int r = 0; r < 4; ++r) {
    auto value = [&](size_t k) { return r < 3 ? waypoints_W[k][r] : yaw[k]; };
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    int i = 0;
    b[i++] = value(0);
    b[i++] = r < 3 ? start.v_W[r] : start.yaw_rate_radps;
    b[i++] = r < 3 ? start.a_W[r] : 0.0;
    b[i++] = r < 3 ? start.j_W[r] : 0.0;
    for (int j = 1; j < N; ++j) {
      b[i++] = value(j);
      b[i++] = value(j);
      i += 6;
    }
    b[i] = value(m - 1);
    const Eigen::VectorXd c = lu.solve(b);
    for (int j = 0; j < N; ++j) segments[j].coeffs.row(r) = c.segment<kCoeffs>(kCoeffs * j);
  }
  return Trajectory(std::move(segments), 0.0);
}

Trajectory HoldAt(const Vec3& p_W, double yaw_rad, double t0_s) {
  constexpr double kHoldPiece_s = 0.1;
  PolynomialSegment s;
  s.duration_s = kHoldPiece_s;
  s.coeffs.col(0) << p_W, yaw_rad;
  return Trajectory({s}, t0_s);
}

namespace {

PolynomialSegment BrakeSegment(const FlatState& f, double T) {
  Require(std::isfinite(T) && T > 0.0, "brake_s", T, "> 0");
  // Velocity, acceleration and jerk zero at T: the last three coefficients.
  Eigen::Matrix3d A;
  A << 3 * T * T, 4 * T * T * T, 5 * T * T * T * T, 6 * T, 12 * T * T, 20 * T * T * T, 6, 24 * T,
      60 * T * T;
  const auto solver = A.partialPivLu();
  PolynomialSegment brake;
  brake.duration_s = T;
  for (int row = 0; row < 3; ++row) {
    const double p0 = f.p_W[row], v0 = f.v_W[row], a0 = f.a_W[row];
    const Eigen::Vector3d c = solver.solve(Eigen::Vector3d(-v0 - a0 * T, -a0, 0.0));
    brake.coeffs.row(row).head<6>() << p0, v0, 0.5 * a0, c[0], c[1], c[2];
  }
  brake.coeffs(3, 0) = f.yaw_rad;
  return brake;
}

}  // namespace

Trajectory BrakeAndHold(const FlatState& f, double brake_s, double hold_s, const Vec3& shift_W) {
  PolynomialSegment brake = BrakeSegment(f, brake_s);
  if (!shift_W.isZero(0.0)) {
    static constexpr double kProfile[4] = {35.0, -84.0, 70.0, -20.0};  // of s^4 .. s^7
    for (int k = 0; k < 4; ++k) {
      const double scale = kProfile[k] / std::pow(brake_s, 4 + k);
      for (int row = 0; row < 3; ++row) brake.coeffs(row, 4 + k) += shift_W[row] * scale;
    }
  }
  PolynomialSegment hold;
  hold.duration_s = hold_s;
  for (int row = 0; row < 3; ++row) hold.coeffs(row, 0) = brake.Evaluate(row, 0, brake_s);
  hold.coeffs(3, 0) = f.yaw_rad;
  return Trajectory({brake, hold}, f.t_s);
}

Trajectory YawScan(const FlatState& from, double max_yaw_rate_radps) {
  Require(std::isfinite(max_yaw_rate_radps) && max_yaw_rate_radps > 0.0, "max_yaw_rate_radps",
          max_yaw_rate_radps, "> 0");
  // Quarter turns: waypoint yaws are unwrapped to the nearest equivalent, so a single 2 pi step
  // would be no turn at all.
  constexpr int kQuarters = 4;
  constexpr double kPeakToMeanRate = 2.3;  // rest-to-rest degree-7 profiles peak at about 2.2x
  const std::vector<Vec3> wp(kQuarters + 1, from.p_W);
  std::vector<double> yaw;
  for (int k = 0; k <= kQuarters; ++k) yaw.push_back(from.yaw_rad + 0.5 * M_PI * k);
  const std::vector<double> T(kQuarters, kPeakToMeanRate * 0.5 * M_PI / max_yaw_rate_radps);
  return MinimumSnapThrough(wp, yaw, T).Retimed(from.t_s);
}

Trajectory BrakeThenScan(const FlatState& f, double brake_s, double max_yaw_rate_radps) {
  if (brake_s <= 0.0) return YawScan(f, max_yaw_rate_radps);
  const PolynomialSegment brake = BrakeSegment(f, brake_s);
  FlatState rest;
  for (int row = 0; row < 3; ++row) rest.p_W[row] = brake.Evaluate(row, 0, brake_s);
  rest.yaw_rad = f.yaw_rad;
  return Trajectory({brake}, f.t_s).FollowedBy(YawScan(rest, max_yaw_rate_radps));
}

}  // namespace eaae
