#include "eaae/exploration/tour.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kImprovement = 1e-9;  // a move must gain at least this much
constexpr int kMaxOrOptSegment = 3;
constexpr double kGoalReach_m = 1.0;  // a path search ends this near its goal, in sight of it

// Held-Karp over the nodes besides start (and end): dp[mask][j], the least cost from start
// through the set `mask` ending at free[j].
OpenTour ExactTour(const std::vector<std::vector<double>>& c, int start, std::optional<int> end,
                   const std::vector<int>& free) {
  const int m = static_cast<int>(free.size());
  OpenTour t;
  t.exact = true;
  if (m == 0) {
    t.order = {start};
    if (end) t.order.push_back(*end);
    t.cost = TourCost(c, t.order);
    return t;
  }
  const size_t states = size_t{1} << m;
  std::vector<double> dp(states * static_cast<size_t>(m), kInf);
  std::vector<int> parent(states * static_cast<size_t>(m), -1);
  auto at = [m](size_t mask, int j) {
    return mask * static_cast<size_t>(m) + static_cast<size_t>(j);
  };
  for (int j = 0; j < m; ++j) dp[at(size_t{1} << j, j)] = c[start][free[j]];
  for (size_t mask = 1; mask < states; ++mask) {
    for (int j = 0; j < m; ++j) {
      const double here = dp[at(mask, j)];
      if (!(mask & (size_t{1} << j)) || here == kInf) continue;
      for (int k = 0; k < m; ++k) {
        if (mask & (size_t{1} << k)) continue;
        const size_t next = mask | (size_t{1} << k);
        const double v = here + c[free[j]][free[k]];
        if (v < dp[at(next, k)]) {
          dp[at(next, k)] = v;
          parent[at(next, k)] = j;
        }
      }
    }
  }
  const size_t full = states - 1;
  int last = 0;
  double best = kInf;
  for (int j = 0; j < m; ++j) {
    const double v = dp[at(full, j)] + (end ? c[free[j]][*end] : 0.0);
    if (v < best) {
      best = v;
      last = j;
    }
  }
  std::vector<int> rev;
  for (size_t mask = full; last >= 0;) {
    rev.push_back(free[last]);
    const int p = parent[at(mask, last)];
    mask &= ~(size_t{1} << last);
    last = p;
  }
  t.order = {start};
  t.order.insert(t.order.end(), rev.rbegin(), rev.rend());
  if (end) t.order.push_back(*end);
  t.cost = best;
  return t;
}

// 2-opt (reverse a stretch) and Or-opt (move a stretch of up to three) over the positions
// [1, last] of the sequence, first improvement, until no move helps. Each move is priced in
// constant time: a reversed stretch's inner legs by prefix sums of the legs forward and
// backward (the costs are asymmetric), a moved stretch by the three legs it breaks and makes.
void ImproveLocally(const std::vector<std::vector<double>>& c, std::vector<int>* seq_in, int last) {
  std::vector<int>& s = *seq_in;
  const int n_pos = static_cast<int>(s.size());  // positions 0..n_pos-1
  auto leg = [&](int from_pos, int to_pos) {
    return c[static_cast<size_t>(s[static_cast<size_t>(from_pos)])]
            [static_cast<size_t>(s[static_cast<size_t>(to_pos)])];
  };
  auto cost_of = [&](int a, int b) { return c[static_cast<size_t>(a)][static_cast<size_t>(b)]; };
  // fwd[p]: the legs forward from position 1 to p; bwd[p]: the same legs flown backward. Only
  // legs between free positions enter, so a leg no tour may take (into the start, out of the
  // end) never does.
  std::vector<double> fwd(static_cast<size_t>(n_pos), 0.0), bwd(static_cast<size_t>(n_pos), 0.0);
  auto prefix = [&] {
    for (int p = 2; p <= last; ++p) {
      fwd[static_cast<size_t>(p)] = fwd[static_cast<size_t>(p - 1)] + leg(p - 1, p);
      bwd[static_cast<size_t>(p)] = bwd[static_cast<size_t>(p - 1)] + leg(p, p - 1);
    }
  };
  prefix();
  bool improved = true;
  while (improved) {
    improved = false;
    for (int i = 1; i < last && !improved; ++i) {
      for (int k = i + 1; k <= last && !improved; ++k) {
        const bool tail = k + 1 < n_pos;
        const double before = leg(i - 1, i) +
                              (fwd[static_cast<size_t>(k)] - fwd[static_cast<size_t>(i)]) +
                              (tail ? leg(k, k + 1) : 0.0);
        const double after =
            leg(i - 1, k) + (bwd[static_cast<size_t>(k)] - bwd[static_cast<size_t>(i)]) +
            (tail ? cost_of(s[static_cast<size_t>(i)], s[static_cast<size_t>(k + 1)]) : 0.0);
        if (after < before - kImprovement) {
          std::reverse(s.begin() + i, s.begin() + k + 1);
          improved = true;
        }
      }
    }
    for (int len = 1; len <= kMaxOrOptSegment && !improved; ++len) {
      for (int i = 1; i + len - 1 <= last && !improved; ++i) {
        const int j = i + len - 1;  // the stretch is positions i..j
        const int first = s[static_cast<size_t>(i)], final = s[static_cast<size_t>(j)];
        const int prev = s[static_cast<size_t>(i - 1)];
        const bool has_next = j + 1 < n_pos;
        const int next = has_next ? s[static_cast<size_t>(j + 1)] : -1;
        const double cut = leg(i - 1, i) + (has_next ? leg(j, j + 1) : 0.0) -
                           (has_next ? cost_of(prev, next) : 0.0);
        // Put it back after position p (outside the stretch, not where it was), before p + 1.
        for (int p = 0; p <= last && !improved; ++p) {
          if (p >= i - 1 && p <= j) continue;
          const bool has_b = p + 1 < n_pos;
          if (!has_b && p != last) continue;
          const int a = s[static_cast<size_t>(p)];
          const int b = has_b ? s[static_cast<size_t>(p + 1)] : -1;
          const double made = cost_of(a, first) + (has_b ? cost_of(final, b) - cost_of(a, b) : 0.0);
          if (made < cut - kImprovement) {
            if (p < i) {
              std::rotate(s.begin() + p + 1, s.begin() + i, s.begin() + j + 1);
            } else {
              std::rotate(s.begin() + i, s.begin() + j + 1, s.begin() + p + 1);
            }
            improved = true;
          }
        }
      }
    }
    if (improved) prefix();
  }
}

}  // namespace

double TourCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& order) {
  double sum = 0.0;
  for (size_t i = 1; i < order.size(); ++i) {
    sum += cost[static_cast<size_t>(order[i - 1])][static_cast<size_t>(order[i])];
  }
  return sum;
}

OpenTour SolveOpenTour(const std::vector<std::vector<double>>& cost, int start,
                       std::optional<int> end, int exact_up_to, int restarts, RandomStream& rng) {
  const int n = static_cast<int>(cost.size());
  for (const auto& row : cost) {
    if (static_cast<int>(row.size()) != n)
      throw ParameterError("tour: the cost matrix is not square");
  }
  if (start < 0 || start >= n || (end && (*end < 0 || *end >= n || *end == start))) {
    throw ParameterError("tour: start or end node out of range");
  }
  std::vector<int> free;
  for (int i = 0; i < n; ++i) {
    if (i != start && (!end || i != *end)) free.push_back(i);
  }
  if (static_cast<int>(free.size()) <= exact_up_to) return ExactTour(cost, start, end, free);
  const int last = static_cast<int>(free.size());  // positions 1..last are free to move
  auto finish = [&](std::vector<int> body) {
    std::vector<int> seq = {start};
    seq.insert(seq.end(), body.begin(), body.end());
    if (end) seq.push_back(*end);
    ImproveLocally(cost, &seq, last);
    return seq;
  };
  // Nearest neighbour first, then the restarts.
  std::vector<int> nn;
  std::vector<bool> used(static_cast<size_t>(n), false);
  int at = start;
  for (size_t step = 0; step < free.size(); ++step) {
    int best = -1;
    for (int j : free) {
      if (!used[static_cast<size_t>(j)] &&
          (best < 0 || cost[static_cast<size_t>(at)][static_cast<size_t>(j)] <
                           cost[static_cast<size_t>(at)][static_cast<size_t>(best)])) {
        best = j;
      }
    }
    used[static_cast<size_t>(best)] = true;
    nn.push_back(best);
    at = best;
  }
  OpenTour t;
  t.order = finish(nn);
  t.cost = TourCost(cost, t.order);
  for (int r = 0; r < restarts; ++r) {
    std::vector<int> body = free;
    std::shuffle(body.begin(), body.end(), rng.engine());
    std::vector<int> seq = finish(body);
    const double v = TourCost(cost, seq);
    if (v < t.cost - kImprovement) {
      t.order = std::move(seq);
      t.cost = v;
    }
  }
  return t;
}

void LegCostModel::Add(const Sample& s, bool score) {
  if (score && !samples_.empty() && s.energy_j > 0.0) {
    error_sum_ += std::abs(Energy_j(s.features) - s.energy_j) / s.energy_j;
    ++scored_;
  }
  samples_.push_back(s);
}

namespace {

Eigen::Matrix<double, 5, 1> LegTerms(const LegFeatures& f) {
  Eigen::Matrix<double, 5, 1> x;
  x << 1.0, f.length_m, f.yaw_change_rad, f.length_m * f.tailwind_mps,
      f.length_m * f.tailwind_mps * f.tailwind_mps;
  return x;
}

// Normal equations of y = w . x over the first n terms, with a small ridge on the slopes.
template <int n>
void FitTerms(const std::vector<LegCostModel::Sample>& samples, double* duration_coef,
              double* energy_coef) {
  constexpr double kRidge = 1e-6;
  using Vec = Eigen::Matrix<double, n, 1>;
  Eigen::Matrix<double, n, n> A = Eigen::Matrix<double, n, n>::Zero();
  Vec bt = Vec::Zero(), be = Vec::Zero();
  for (const LegCostModel::Sample& s : samples) {
    const Vec x = LegTerms(s.features).template head<n>();
    A += x * x.transpose();
    bt += x * s.duration_s;
    be += x * s.energy_j;
  }
  A += kRidge * Eigen::Matrix<double, n, n>::Identity();
  const Vec wt = A.ldlt().solve(bt), we = A.ldlt().solve(be);
  for (int i = 0; i < n; ++i) {
    duration_coef[i] = wt[i];
    energy_coef[i] = we[i];
  }
}

}  // namespace

void LegCostModel::Fit() {
  const bool wind = std::any_of(samples_.begin(), samples_.end(),
                                [](const Sample& s) { return s.features.tailwind_mps != 0.0; });
  std::fill(std::begin(duration_coef_), std::end(duration_coef_), 0.0);
  std::fill(std::begin(energy_coef_), std::end(energy_coef_), 0.0);
  // Without wind along any leg the wind terms are zero columns: the three-term fit alone.
  if (wind) {
    FitTerms<kTerms>(samples_, duration_coef_, energy_coef_);
  } else {
    FitTerms<3>(samples_, duration_coef_, energy_coef_);
  }
}

double LegCostModel::Duration_s(const LegFeatures& f) const {
  const Eigen::Matrix<double, 5, 1> x = LegTerms(f);
  double y = 0.0;
  for (int i = 0; i < kTerms; ++i) y += duration_coef_[i] * x[i];
  return std::max(0.0, y);
}

double LegCostModel::Energy_j(const LegFeatures& f) const {
  const Eigen::Matrix<double, 5, 1> x = LegTerms(f);
  double y = 0.0;
  for (int i = 0; i < kTerms; ++i) y += energy_coef_[i] * x[i];
  return std::max(0.0, y);
}

namespace {

bool StraightLikelyFree(const CollisionChecker& map, const Vec3& a, const Vec3& b, double step_m) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
  for (int i = 0; i <= n; ++i) {
    if (!map.IsLikelyFree(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

}  // namespace

FreePathLengths::FreePathLengths(const CollisionChecker& free_space, double grid_m,
                                 int max_expansions, double weight, FreePathScratch* scratch)
    : free_space_(free_space),
      grid_m_(grid_m),
      max_expansions_(max_expansions),
      weight_(weight),
      origin_W_(free_space.bounds().min_W),
      s_(scratch != nullptr ? *scratch : own_) {
  const Vec3 extent = free_space.bounds().max_W - origin_W_;
  for (int i = 0; i < 3; ++i) {
    dims_[i] = std::max(1, static_cast<int>(std::ceil(extent[i] / grid_m_)));
  }
  const auto cells = static_cast<size_t>(dims_.cast<std::int64_t>().prod());
  // A new map state: every cell untested. A wrapped stamp clears its array once.
  if (s_.free.size() != cells || ++s_.map == 0) {
    s_.free.assign(cells, 0);
    s_.free_stamp.assign(cells, 0);
    s_.g.assign(cells, kUnreached);
    s_.parent.assign(cells, -1);
    s_.stamp.assign(cells, 0);
    s_.map = 1;
    s_.search = 0;
  }
  // The 26 neighbours in a fixed order (z, then y, then x outermost first).
  size_t n = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Eigen::Vector3i d(dx, dy, dz);
        steps_[n++] = {d, Linear(d), static_cast<float>(grid_m_ * std::sqrt(d.squaredNorm()))};
      }
    }
  }
}

Eigen::Vector3i FreePathLengths::CoordOf(std::int64_t i) const {
  const std::int64_t x = i % dims_.x(), yz = i / dims_.x();
  return Eigen::Vector3i(static_cast<int>(x), static_cast<int>(yz % dims_.y()),
                         static_cast<int>(yz / dims_.y()));
}

Vec3 FreePathLengths::Center(const Eigen::Vector3i& c) const {
  return origin_W_ + grid_m_ * (c.cast<double>() + Vec3::Constant(0.5));
}

Eigen::Vector3i FreePathLengths::CellOf(const Vec3& p_W) const {
  Eigen::Vector3i c;
  for (int i = 0; i < 3; ++i) {
    c[i] = std::clamp(static_cast<int>(std::floor((p_W[i] - origin_W_[i]) / grid_m_)), 0,
                      dims_[i] - 1);
  }
  return c;
}

std::int64_t FreePathLengths::Linear(const Eigen::Vector3i& c) const {
  return c.x() + static_cast<std::int64_t>(dims_.x()) *
                     (c.y() + static_cast<std::int64_t>(dims_.y()) * c.z());
}

bool FreePathLengths::CellFree(std::int64_t linear, const Eigen::Vector3i& c) {
  const auto i = static_cast<size_t>(linear);
  if (s_.free_stamp[i] != s_.map) {
    s_.free[i] = free_space_.IsLikelyFree(Center(c)) ? 1 : 0;
    s_.free_stamp[i] = s_.map;
  }
  return s_.free[i] == 1;
}

bool FreePathLengths::StraightFree(const Vec3& a, const Vec3& b) const {
  return StraightLikelyFree(free_space_, a, b, 0.5 * grid_m_);
}

bool FreePathLengths::StillFree(const Vec3& a, const Vec3& b, const FreePath& path) {
  switch (path.kind) {
    case FreePath::Kind::kStraight:
      return StraightFree(a, b);
    case FreePath::Kind::kDetour:
      return false;
    case FreePath::Kind::kSearched:
      break;
  }
  if (path.waypoints_W.empty()) return false;
  // The search entered every cell after the start's, and ended in sight of b.
  for (size_t k = 1; k < path.waypoints_W.size(); ++k) {
    const Eigen::Vector3i c = CellOf(path.waypoints_W[k]);
    if (!CellFree(Linear(c), c)) return false;
  }
  return StraightFree(path.waypoints_W.back(), b);
}

FreePath FreePathLengths::Path(const Vec3& a, const Vec3& b) {
  FreePath out;
  const double straight = (b - a).norm();
  if (StraightFree(a, b)) {
    out.length_m = straight;
    return out;
  }
  // Weighted A* from a's cell; the goal is reached from a free cell within kGoalReach_m of b
  // with a likely-free straight line to it (cells beside a viewpoint at a frontier are often
  // not likely free themselves).
  const double reach_m = std::max(kGoalReach_m, std::sqrt(3.0) * grid_m_);
  const Eigen::Vector3i start = CellOf(a);
  // Distances of this search: valid where the cell's stamp is this search's.
  if (++s_.search == 0) {
    std::fill(s_.stamp.begin(), s_.stamp.end(), 0);
    s_.search = 1;
  }
  const std::uint32_t search = s_.search;
  auto g_of = [&](std::int64_t i) {
    return s_.stamp[static_cast<size_t>(i)] == search ? s_.g[static_cast<size_t>(i)] : kUnreached;
  };
  auto set_g = [&](std::int64_t i, float v, std::int64_t from) {
    s_.stamp[static_cast<size_t>(i)] = search;
    s_.g[static_cast<size_t>(i)] = v;
    s_.parent[static_cast<size_t>(i)] = from;
  };
  const auto w = static_cast<float>(weight_);
  auto h = [&](const Eigen::Vector3i& c) { return w * static_cast<float>((b - Center(c)).norm()); };
  set_g(Linear(start), static_cast<float>((Center(start) - a).norm()), -1);
  // The open set: a binary heap (as std::priority_queue keeps one) in memory kept between
  // searches.
  using Entry = FreePathScratch::Entry;
  auto later = [](const Entry& x, const Entry& y) { return x.first > y.first; };
  std::vector<Entry>& open = s_.open;
  open.clear();
  auto push = [&](float f, std::int64_t i) {
    open.emplace_back(f, i);
    std::push_heap(open.begin(), open.end(), later);
  };
  push(g_of(Linear(start)) + h(start), Linear(start));
  for (int expansions = 0; !open.empty() && expansions < max_expansions_; ++expansions) {
    std::pop_heap(open.begin(), open.end(), later);
    const auto [f, ic] = open.back();
    open.pop_back();
    const Eigen::Vector3i c = CoordOf(ic);
    const float gc = g_of(ic);
    if (f > gc + h(c) + 1e-4f) continue;  // a stale entry
    const Vec3 p = Center(c);
    if ((b - p).norm() <= reach_m && StraightFree(p, b)) {
      out.kind = FreePath::Kind::kSearched;
      out.length_m = gc + (b - p).norm();
      for (std::int64_t i = ic; i >= 0; i = s_.parent[static_cast<size_t>(i)]) {
        out.waypoints_W.push_back(Center(CoordOf(i)));
      }
      std::reverse(out.waypoints_W.begin(), out.waypoints_W.end());
      return out;
    }
    // Cells off the lattice's faces need a bounds test; inner cells' neighbours are all in it.
    const bool inner = (c.array() > 0).all() && (c.array() < dims_.array() - 1).all();
    for (const Step& st : steps_) {
      const Eigen::Vector3i q = c + st.d;
      if (!inner && ((q.array() < 0).any() || (q.array() >= dims_.array()).any())) continue;
      const std::int64_t iq = ic + st.offset;
      if (!CellFree(iq, q)) continue;
      const float gq = gc + st.length_m;
      if (g_of(iq) <= gq) continue;
      set_g(iq, gq, ic);
      push(gq + h(q), iq);
    }
  }
  out.kind = FreePath::Kind::kDetour;
  out.length_m = kDetour * straight;
  return out;
}

size_t PathLengthCache::KeyHash::operator()(const Key& k) const {
  size_t h = 0;
  for (double v : k) {
    h ^= std::hash<double>{}(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  }
  return h;
}

void PathLengthCache::NextDecision() {
  ++decision_;
  reused_ = searched_ = joined_ = 0;
}

PathLength PathLengthCache::Length(FreePathLengths& paths, const Vec3& a, const Vec3& b,
                                   double via_m) {
  const bool a_first = std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  const Vec3& from = a_first ? a : b;
  const Vec3& to = a_first ? b : a;
  auto of = [](const FreePath& p) {
    return PathLength{p.length_m, p.kind != FreePath::Kind::kDetour};
  };
  const Key key{from.x(), from.y(), from.z(), to.x(), to.y(), to.z()};
  if (max_age_ > 0) {
    auto it = pairs_.find(key);
    if (it != pairs_.end() && decision_ - it->second.decision <= max_age_) {
      Entry& e = it->second;
      if (e.path.kind != FreePath::Kind::kStraight && paths.StraightFree(from, to)) {
        e.path = FreePath{FreePath::Kind::kStraight, (to - from).norm(), {}};
      }
      if (e.path.kind == FreePath::Kind::kDetour || paths.StillFree(from, to, e.path)) {
        ++reused_;
        return via_m < e.path.length_m ? PathLength{via_m, true} : of(e.path);
      }
    }
  }
  if (via_m < std::numeric_limits<double>::infinity() && !paths.StraightFree(from, to)) {
    ++joined_;
    return PathLength{via_m, true};
  }
  ++searched_;
  FreePath found = paths.Path(from, to);
  const PathLength out = of(found);
  if (max_age_ > 0) pairs_[key] = Entry{std::move(found), decision_};
  return out;
}

std::vector<std::vector<double>> PairLengths(PathLengthCache& cache, FreePathLengths& paths,
                                             const std::vector<Vec3>& points_W, bool join) {
  const size_t n = points_W.size();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> length(n, std::vector<double>(n, 0.0));
  std::vector<std::vector<double>> known(n, std::vector<double>(n, kNone));  // of known paths
  for (size_t i = 0; i < n; ++i) known[i][i] = 0.0;
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 0; i + 1 < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
  }
  auto straight = [&](const std::pair<size_t, size_t>& p) {
    return (points_W[p.first] - points_W[p.second]).squaredNorm();
  };
  if (join) {
    std::stable_sort(pairs.begin(), pairs.end(),
                     [&](const auto& x, const auto& y) { return straight(x) < straight(y); });
  }
  auto via = [&](size_t i, size_t j) {
    double best = kNone;
    if (!join) return best;
    for (size_t k = 0; k < n; ++k) {
      if (k != i && k != j) best = std::min(best, known[i][k] + known[k][j]);
    }
    return best;
  };
  for (const auto& [i, j] : pairs) {
    const PathLength l = cache.Length(paths, points_W[i], points_W[j], via(i, j));
    length[i][j] = length[j][i] = l.length_m;
    if (l.known) known[i][j] = known[j][i] = l.length_m;
  }
  return length;
}

void PathLengthCache::Retain(const std::vector<Vec3>& points_W) {
  auto known = [&](double x, double y, double z) {
    for (const Vec3& p : points_W) {
      if (p.x() == x && p.y() == y && p.z() == z) return true;
    }
    return false;
  };
  for (auto it = pairs_.begin(); it != pairs_.end();) {
    const Key& k = it->first;
    if (known(k[0], k[1], k[2]) && known(k[3], k[4], k[5])) {
      ++it;
    } else {
      it = pairs_.erase(it);
    }
  }
}

}  // namespace eaae
