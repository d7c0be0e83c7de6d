#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/core/trajectory.hpp"

namespace eaae {
namespace {

TEST(TrajectoryFromSamples, MatchesSamplesExactly) {
  std::vector<TrajectorySample> s(3);
  s[0] = {0.0, Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 0, 0), 0.0};
  s[1] = {1.0, Vec3(1, 0.5, 1), Vec3(1, 1, 0), Vec3(0, 1, 0), 0.5};
  s[2] = {2.5, Vec3(2, 2, 1.5), Vec3(0, 0, 0), Vec3(0, 0, 0), 1.0};
  const Trajectory t = TrajectoryFromSamples(s);
  EXPECT_DOUBLE_EQ(t.StartTime(), 0.0);
  EXPECT_DOUBLE_EQ(t.EndTime(), 2.5);
  for (const auto& x : s) {
    const FlatState f = t.Sample(x.t_s);
    EXPECT_NEAR((f.p_W - x.p_W).norm(), 0.0, 1e-9);
    EXPECT_NEAR((f.v_W - x.v_W).norm(), 0.0, 1e-9);
    EXPECT_NEAR((f.a_W - x.a_W).norm(), 0.0, 1e-9);
    EXPECT_NEAR(f.yaw_rad, x.yaw_rad, 1e-9);
  }
}

TEST(TrajectoryFromSamples, ContinuousAcrossKnots) {
  std::vector<TrajectorySample> s(4);
  for (int i = 0; i < 4; ++i) {
    s[i] = {0.7 * i, Vec3(std::sin(i), std::cos(i), 1.0), Vec3(i, -i, 0.1), Vec3(0.5, 0, -0.2),
            0.1 * i};
  }
  const Trajectory t = TrajectoryFromSamples(s);
  for (int i = 1; i < 3; ++i) {
    const FlatState a = t.Sample(0.7 * i - 1e-9), b = t.Sample(0.7 * i + 1e-9);
    EXPECT_NEAR((a.p_W - b.p_W).norm(), 0.0, 1e-6);
    EXPECT_NEAR((a.v_W - b.v_W).norm(), 0.0, 1e-6);
    EXPECT_NEAR((a.a_W - b.a_W).norm(), 0.0, 1e-5);
    EXPECT_NEAR(a.yaw_rad, b.yaw_rad, 1e-6);
  }
}

TEST(TrajectoryFromSamples, UnwrapsYawAcrossPi) {
  std::vector<TrajectorySample> s(2);
  s[0] = {0.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 3.0};
  s[1] = {1.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), -3.0};
  const Trajectory t = TrajectoryFromSamples(s);
  // The short way round is through pi, not back through zero.
  EXPECT_GT(t.Sample(0.5).yaw_rad, 3.0);
}

TEST(TrajectoryFromSamples, RejectsBadInput) {
  std::vector<TrajectorySample> one(1);
  EXPECT_THROW(TrajectoryFromSamples(one), ParameterError);
  std::vector<TrajectorySample> s(2);
  s[1].t_s = 0.0;
  EXPECT_THROW(TrajectoryFromSamples(s), ParameterError);
  s[1].t_s = 1.0;
  s[1].p_W.x() = std::nan("");
  EXPECT_THROW(TrajectoryFromSamples(s), ParameterError);
}

TEST(Trajectory, ClampsOutsideItsSpan) {
  std::vector<TrajectorySample> s(2);
  s[0] = {1.0, Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3::Zero(), 0.0};
  s[1] = {2.0, Vec3(1, 0, 1), Vec3(1, 0, 0), Vec3::Zero(), 0.0};
  const Trajectory t = TrajectoryFromSamples(s);
  EXPECT_NEAR(t.Sample(0.0).p_W.x(), 0.0, 1e-12);
  EXPECT_NEAR(t.Sample(5.0).p_W.x(), 1.0, 1e-12);
  EXPECT_NEAR(t.Sample(5.0).v_W.norm(), 0.0, 1e-12);  // held at rest after the end
  EXPECT_EQ(t.SampleUniform(0.3).size(), 5u);         // 1.0 1.3 1.6 1.9 and the end 2.0
}

TEST(MinimumSnap, PassesWaypointsRestToRestAndIsSmooth) {
  const std::vector<Vec3> wp = {Vec3(0, 0, 1), Vec3(2, 1, 1.5), Vec3(4, -1, 1), Vec3(5, 0, 2)};
  const std::vector<double> yaw = {0.0, 0.5, 1.0, 0.0};
  const std::vector<double> T = {1.5, 1.0, 2.0};
  const Trajectory t = MinimumSnapThrough(wp, yaw, T);
  EXPECT_NEAR(t.Duration(), 4.5, 1e-12);
  double knot = 0.0;
  for (size_t i = 0; i < wp.size(); ++i) {
    EXPECT_NEAR((t.Sample(knot).p_W - wp[i]).norm(), 0.0, 1e-8) << i;
    if (i < T.size()) knot += T[i];
  }
  EXPECT_NEAR(t.Sample(0.0).v_W.norm() + t.Sample(0.0).a_W.norm() + t.Sample(0.0).j_W.norm(), 0,
              1e-8);
  EXPECT_NEAR(t.Sample(4.5).v_W.norm() + t.Sample(4.5).a_W.norm(), 0.0, 1e-8);
  for (double k : {1.5, 2.5}) {
    const FlatState a = t.Sample(k - 1e-7), b = t.Sample(k + 1e-7);
    EXPECT_NEAR((a.j_W - b.j_W).norm(), 0.0, 1e-4);
  }
}

TEST(MinimumSnap, StartsWithTheGivenDerivatives) {
  const std::vector<Vec3> wp = {Vec3(0, 0, 1), Vec3(3, 1, 1)};
  const std::vector<double> yaw = {0.0, 1.0}, T = {2.0};
  StartDerivatives d;
  d.v_W = Vec3(1.5, -0.5, 0.2);
  d.a_W = Vec3(0.5, 1.0, 0.0);
  d.yaw_rate_radps = 0.4;
  const FlatState s = MinimumSnapThrough(wp, yaw, T, d).Sample(0.0);
  EXPECT_NEAR((s.v_W - d.v_W).norm(), 0.0, 1e-9);
  EXPECT_NEAR((s.a_W - d.a_W).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.yaw_rate_radps, 0.4, 1e-9);
}

TEST(MinimumSnap, HasLessSnapThanAnotherSplineThroughTheSameWaypoints) {
  const std::vector<Vec3> wp = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 2, 0), Vec3(4, 0, 0)};
  const std::vector<double> yaw(4, 0.0), T = {1.0, 1.0, 1.0};
  const Trajectory snap = MinimumSnapThrough(wp, yaw, T);
  std::vector<TrajectorySample> s(4);
  for (int i = 0; i < 4; ++i) {
    const FlatState f = snap.Sample(i * 1.0);
    s[i] = {i * 1.0, wp[i], f.v_W * 1.1, f.a_W * 0.9, 0.0};  // perturbed knot derivatives
  }
  const Trajectory other = TrajectoryFromSamples(s);
  auto snap_cost = [](const Trajectory& t) {
    double c = 0.0;
    const double h = 1e-3;
    for (double x = h; x < t.Duration() - h; x += 0.01) {
      const Vec3 jm = t.Sample(x - h).j_W, jp = t.Sample(x + h).j_W;
      c += ((jp - jm) / (2 * h)).squaredNorm() * 0.01;
    }
    return c;
  };
  EXPECT_LT(snap_cost(snap), snap_cost(other));
}

TEST(Trajectory, SliceIsExactAndFollowedByJoinsInTime) {
  const std::vector<Vec3> wp = {Vec3(0, 0, 1), Vec3(2, 1, 1.5), Vec3(3, -1, 1), Vec3(5, 0, 2)};
  const std::vector<double> yaw = {0.0, 0.5, 1.0, -0.5};
  const std::vector<double> T = {1.2, 0.9, 1.5};
  const Trajectory t = MinimumSnapThrough(wp, yaw, T).Retimed(10.0);
  const Trajectory s = t.Slice(10.5, 12.8);  // cuts inside the first and the third piece
  EXPECT_NEAR(s.StartTime(), 10.5, 1e-12);
  EXPECT_NEAR(s.EndTime(), 12.8, 1e-12);
  EXPECT_EQ(s.segments().size(), 3u);
  for (double x = 10.5; x <= 12.8; x += 0.013) {
    const FlatState a = t.Sample(x), b = s.Sample(x);
    EXPECT_NEAR((a.p_W - b.p_W).norm(), 0.0, 1e-9) << x;
    EXPECT_NEAR((a.v_W - b.v_W).norm(), 0.0, 1e-9) << x;
    EXPECT_NEAR((a.a_W - b.a_W).norm(), 0.0, 1e-8) << x;
    EXPECT_NEAR((a.j_W - b.j_W).norm(), 0.0, 1e-7) << x;
    EXPECT_NEAR(a.yaw_rad - b.yaw_rad, 0.0, 1e-9) << x;
  }
  EXPECT_NEAR(t.Slice(-5.0, 100.0).Duration(), t.Duration(), 1e-12);  // clamped
  EXPECT_TRUE(t.Slice(11.0, 11.0).empty());
  // The two halves joined give back the whole.
  const Trajectory joined = t.Slice(10.0, 11.7).FollowedBy(t.Slice(11.7, 20.0).Retimed(0.0));
  EXPECT_NEAR(joined.Duration(), t.Duration(), 1e-12);
  for (double x = 10.0; x <= t.EndTime(); x += 0.05) {
    EXPECT_NEAR((joined.Sample(x).p_W - t.Sample(x).p_W).norm(), 0.0, 1e-9) << x;
  }
}

// From 3 m/s along x with no acceleration, the minimum-jerk brake covers 0.4 v0 T (the velocity
// is v0 (1 - s)^3 (1 + 3 s) in s = t / T) and rests there for the hold.
TEST(BrakeAndHold, StopsAtFourTenthsOfTheSpeedTimesTheBrake) {
  FlatState f;
  f.t_s = 10.0;
  f.p_W = Vec3(1, 2, 3);
  f.v_W = Vec3(3, 0, -1);
  f.yaw_rad = 0.7;
  const double T = 2.0;
  const Trajectory b = BrakeAndHold(f, T, 1.0);
  EXPECT_DOUBLE_EQ(b.StartTime(), 10.0);
  EXPECT_NEAR(b.EndTime(), 13.0, 1e-12);
  const FlatState s0 = b.Sample(10.0);
  EXPECT_LT((s0.v_W - f.v_W).norm(), 1e-12);
  EXPECT_LT(s0.a_W.norm(), 1e-12);
  const Vec3 rest = f.p_W + 0.4 * f.v_W * T;
  for (double t : {12.0, 12.5, 13.0}) {
    const FlatState s = b.Sample(t);
    EXPECT_LT((s.p_W - rest).norm(), 1e-9) << t;
    EXPECT_LT(s.v_W.norm(), 1e-9) << t;
    EXPECT_LT(s.a_W.norm(), 1e-9) << t;
    EXPECT_DOUBLE_EQ(s.yaw_rad, 0.7);
  }
  // Halfway the velocity is v0 (1/2)^3 (5/2) = 5/16 v0.
  EXPECT_LT((b.Sample(11.0).v_W - 5.0 / 16.0 * f.v_W).norm(), 1e-9);
  EXPECT_THROW(BrakeAndHold(f, 0.0, 1.0), ParameterError);
}

// A shifted brake starts as the plain one, rests shift_W beyond the plain one's rest point, and
// differs from it by the rest-to-rest profile: half the shift at half time, at most
// kShiftPeakAcc |shift| / T^2 in acceleration, that peak at s = 0.2764 or 0.7236.
TEST(BrakeAndHold, AShiftMovesTheRestPointByARestToRestProfile) {
  FlatState f;
  f.t_s = 2.0;
  f.p_W = Vec3(1, 2, 3);
  f.v_W = Vec3(2, -1, 0);
  f.a_W = Vec3(0.3, 0.4, 0);
  const double T = 1.5;
  const Vec3 shift(0.2, 0.6, 0.0);
  const Trajectory plain = BrakeAndHold(f, T, 1.0);
  const Trajectory moved = BrakeAndHold(f, T, 1.0, shift);
  const FlatState s0 = moved.Sample(2.0);
  EXPECT_LT((s0.p_W - f.p_W).norm(), 1e-12);
  EXPECT_LT((s0.v_W - f.v_W).norm(), 1e-12);
  EXPECT_LT((s0.a_W - f.a_W).norm(), 1e-12);
  const FlatState rest = moved.Sample(2.0 + T);
  EXPECT_LT((rest.p_W - (plain.Sample(2.0 + T).p_W + shift)).norm(), 1e-9);
  EXPECT_LT(rest.v_W.norm(), 1e-9);
  EXPECT_LT(rest.a_W.norm(), 1e-9);
  EXPECT_LT((moved.Sample(3.0 + T).p_W - rest.p_W).norm(), 1e-12);  // held there
  EXPECT_LT(
      (moved.Sample(2.0 + 0.5 * T).p_W - plain.Sample(2.0 + 0.5 * T).p_W - 0.5 * shift).norm(),
      1e-9);
  double peak = 0.0, peak_t = 0.0;
  for (double t = 2.0; t <= 2.0 + T; t += 1e-4) {
    const double a = (moved.Sample(t).a_W - plain.Sample(t).a_W).norm();
    if (a > peak) peak = a, peak_t = t;
  }
  EXPECT_NEAR(peak, kShiftPeakAcc * shift.norm() / (T * T), 1e-6);
  const double s_peak = (peak_t - 2.0) / T;
  EXPECT_NEAR(std::min(std::abs(s_peak - 0.2764), std::abs(s_peak - 0.7236)), 0.0, 1e-3);
  // No shift: the plain brake, to the bit.
  const Trajectory none = BrakeAndHold(f, T, 1.0, Vec3::Zero());
  for (double t = 2.0; t <= 4.0; t += 0.1) EXPECT_EQ(none.Sample(t).p_W, plain.Sample(t).p_W);
}

// A scan from a moving state continues its velocity and acceleration, rests where the brake ends
// and turns a whole turn there; from rest, the turn alone where it is.
TEST(BrakeThenScan, BrakesFromTheMotionThenTurnsAtRest) {
  FlatState f;
  f.t_s = 5.0;
  f.p_W = Vec3(0, 0, 1.5);
  f.v_W = Vec3(-3.2, 1.2, 1.0);
  f.a_W = Vec3(0.5, 0, -0.2);
  f.yaw_rad = -1.0;
  const double max_rate = 1.0, T = 3.0;
  const Trajectory scan = BrakeThenScan(f, T, max_rate);
  const FlatState s0 = scan.Sample(5.0);
  EXPECT_LT((s0.p_W - f.p_W).norm(), 1e-12);
  EXPECT_LT((s0.v_W - f.v_W).norm(), 1e-12);
  EXPECT_LT((s0.a_W - f.a_W).norm(), 1e-12);
  const Trajectory brake = BrakeAndHold(f, T, 1.0);
  const Vec3 rest = brake.Sample(brake.EndTime()).p_W;
  const FlatState at_rest = scan.Sample(5.0 + T);
  EXPECT_LT((at_rest.p_W - rest).norm(), 1e-9);
  EXPECT_LT(at_rest.v_W.norm(), 1e-9);
  const FlatState end = scan.Sample(scan.EndTime());
  EXPECT_LT((end.p_W - rest).norm(), 1e-9);
  EXPECT_NEAR(end.yaw_rad, f.yaw_rad + 2.0 * std::numbers::pi, 1e-9);
  // The turn keeps to the yaw-rate limit and to the place.
  const Trajectory turn = YawScan(at_rest, max_rate);
  EXPECT_NEAR(scan.EndTime() - (5.0 + T), turn.Duration(), 1e-9);
  for (double t = 5.0 + T; t <= scan.EndTime(); t += 0.01) {
    const FlatState s = scan.Sample(t);
    EXPECT_LE(std::abs(s.yaw_rate_radps), max_rate * 1.01) << t;
    EXPECT_LT((s.p_W - rest).norm(), 1e-9) << t;
  }
  // No brake: the turn from where it is.
  const Trajectory in_place = BrakeThenScan(f, 0.0, max_rate);
  EXPECT_LT((in_place.Sample(6.0).p_W - f.p_W).norm(), 1e-12);
  EXPECT_LT(in_place.Sample(5.0).v_W.norm(), 1e-12);
}

TEST(RandomStream, SeededAndIndependentByName) {
  RandomStream a(7, "sensor"), b(7, "sensor"), c(7, "clustering"), d(8, "sensor");
  const double va = a.Uniform(0, 1);
  EXPECT_EQ(va, b.Uniform(0, 1));
  EXPECT_NE(va, c.Uniform(0, 1));
  EXPECT_NE(va, d.Uniform(0, 1));
}

TEST(FloorToInt, IsTheFloorAndStaysAtIntMinOutsideTheRange) {
  for (double x : {0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.999999, -2.000001, 12345.67, -12345.67,
                   1e-300, -1e-300, 2147483646.5, -2147483647.5}) {
    EXPECT_EQ(FloorToInt(x), static_cast<int>(std::floor(x))) << x;
  }
  // A ray end a voxel key from a walk: -0.3 / 0.1 is -2.9999999999999996, floor -3.
  EXPECT_EQ(FloorToInt(-0.3 * 10.0), -3);
  const int lowest = std::numeric_limits<int>::min();
  for (double x : {-1e12, -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_EQ(FloorToInt(x), lowest) << x;
  }
}

TEST(WrapAngle, IntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5 + 4 * std::numbers::pi), 0.5, 1e-12);
}

}  // namespace
}  // namespace eaae
