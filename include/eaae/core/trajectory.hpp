#pragma once
// Time-parameterised reference trajectories: the one representation every planner produces and
// the controller and energy estimator consume.
#include <span>
#include <vector>

#include "eaae/core/types.hpp"

namespace eaae {

/// Flat outputs of a quadrotor at one time: position, its derivatives, yaw and yaw rate, all in
/// the world frame W.
struct FlatState {
  double t_s{0.0};
  Vec3 p_W{Vec3::Zero()};
  Vec3 v_W{Vec3::Zero()};
  Vec3 a_W{Vec3::Zero()};
  Vec3 j_W{Vec3::Zero()};
  double yaw_rad{0.0};
  double yaw_rate_radps{0.0};
};

/// One polynomial piece in local time tau in [0, duration]. Rows of `coeffs` are x, y, z, yaw;
/// column k multiplies tau^k (degree at most 7).
struct PolynomialSegment {
  static constexpr int kMaxDegree = 7;
  using Coefficients = Eigen::Matrix<double, 4, kMaxDegree + 1>;
  double duration_s{0.0};
  Coefficients coeffs{Coefficients::Zero()};

  /// The d-th derivative (d in 0..4) of row `row` at local time tau.
  double Evaluate(int row, int derivative, double tau_s) const;
};

/// Piecewise-polynomial trajectory, continuous where its builder made it so. Evaluation before
/// the start holds the first state, after the end holds the last position and yaw at rest.
class Trajectory {
 public:
  Trajectory() = default;
  /// Segments in order; the first starts at t0_s. Throws ParameterError on a non-positive or
  /// non-finite duration or non-finite coefficient.
  Trajectory(std::vector<PolynomialSegment> segments, double t0_s = 0.0);

  bool empty() const { return segments_.empty(); }
  double StartTime() const { return t0_s_; }
  double EndTime() const { return t0_s_ + (ends_s_.empty() ? 0.0 : ends_s_.back()); }
  double Duration() const { return EndTime() - StartTime(); }
  const std::vector<PolynomialSegment>& segments() const { return segments_; }

  /// Flat state at absolute time t (clamped to the trajectory's span as documented above).
  FlatState Sample(double t_s) const;
  /// Samples every dt_s from start to end, the end always included.
  std::vector<FlatState> SampleUniform(double dt_s) const;
  /// Length of the position path, integrated numerically at step dt_s.
  double PathLength(double dt_s = 0.01) const;
  /// The same trajectory shifted in time so that it starts at t0_s.
  Trajectory Retimed(double t0_s) const;
  /// True when every coefficient is finite (guards the controller against NaN references).
  bool IsFinite() const;
  /// The part over [from_s, to_s] (clamped to the span), exactly: the pieces cut there are
  /// re-expanded about the cut. Empty when the clamped interval is shorter than 1 us.
  Trajectory Slice(double from_s, double to_s) const;
  /// This trajectory followed by `next` shifted to start at this one's end.
  Trajectory FollowedBy(const Trajectory& next) const;

 private:
  std::vector<PolynomialSegment> segments_;
  std::vector<double> ends_s_;  // cumulative end time of each segment, relative to t0_s_
  double t0_s_{0.0};
};

/// A sample as given in a trajectory file: time, position, velocity, acceleration and yaw.
struct TrajectorySample {
  double t_s{0.0};
  Vec3 p_W{Vec3::Zero()};
  Vec3 v_W{Vec3::Zero()};
  Vec3 a_W{Vec3::Zero()};
  double yaw_rad{0.0};
};

/// Interpolates samples (t strictly increasing, at least two) with quintic Hermite pieces that
/// match position, velocity and acceleration at both ends of each interval, and a cubic Hermite
/// yaw through the unwrapped yaw samples (rates from central differences, zero at the ends).
/// Throws ParameterError on fewer than two samples, non-increasing time or non-finite values.
Trajectory TrajectoryFromSamples(std::span<const TrajectorySample> samples);

/// Velocity, acceleration, jerk and yaw rate at a trajectory's start (zero: at rest).
struct StartDerivatives {
  Vec3 v_W{Vec3::Zero()};
  Vec3 a_W{Vec3::Zero()};
  Vec3 j_W{Vec3::Zero()};
  double yaw_rate_radps{0.0};
};

/// Minimum-snap trajectory through waypoints (at least two) with the given segment durations
/// (one fewer than waypoints): degree-7 pieces, continuous to the 6th derivative at interior
/// waypoints, starting with the given derivatives and ending at rest (zero velocity,
/// acceleration and jerk). Yaw follows the same construction on the unwrapped yaw values.
Trajectory MinimumSnapThrough(std::span<const Vec3> waypoints_W, std::span<const double> yaws_rad,
                              std::span<const double> durations_s,
                              const StartDerivatives& start = StartDerivatives{});

/// At rest at p_W with the yaw from t0_s on (a trajectory holds its end).
Trajectory HoldAt(const Vec3& p_W, double yaw_rad, double t0_s);

/// From the flat state f (at its time f.t_s) to rest in brake_s > 0: per axis the quintic
/// p0 + v0 t + a0 t^2/2 + c3 t^3 + c4 t^4 + c5 t^5 with velocity, acceleration and jerk zero at
/// brake_s (from f.a_W = 0 it covers 0.4 f.v_W brake_s); the yaw held. Then held at rest for
/// hold_s > 0. `shift_W` moves the rest point by that much: the rest-to-rest profile
/// shift_W (35 s^4 - 84 s^5 + 70 s^6 - 20 s^7), s = t / brake_s, is added (its velocity,
/// acceleration and jerk zero at both ends; its peak acceleration kShiftPeakAcc |shift_W| /
/// brake_s^2). Throws ParameterError on a non-positive duration.
Trajectory BrakeAndHold(const FlatState& f, double brake_s, double hold_s,
                        const Vec3& shift_W = Vec3::Zero());
/// The peak of |d^2/ds^2 (35 s^4 - 84 s^5 + 70 s^6 - 20 s^7)| on [0, 1] (at s = 0.2764 and 0.7236).
inline constexpr double kShiftPeakAcc = 7.5131884;

/// A full turn in place, in four quarter turns at rest to rest, from p and yaw of `from` at
/// from.t_s, the mean rate such that the peak is about max_yaw_rate_radps.
Trajectory YawScan(const FlatState& from, double max_yaw_rate_radps);

/// Brakes from f to rest in brake_s (as BrakeAndHold), then turns there as YawScan: position,
/// velocity and acceleration continue f's, and the turn starts at rest. brake_s <= 0: the turn
/// alone, from f's position and yaw.
Trajectory BrakeThenScan(const FlatState& f, double brake_s, double max_yaw_rate_radps);

}  // namespace eaae
