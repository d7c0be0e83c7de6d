// The tour policies' part of a decision: leg costs between every pair of tour points by the
// fitted leg model, the tour over them, the first legs worth planning in full, and the rest of
// the tour from each.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "eaae/core/timing.hpp"
#include "eaae/dynamics/models.hpp"
#include "eaae/exploration/decision.hpp"

namespace eaae {
namespace {

constexpr double kNever = 1e18;  // the cost of a leg no tour may take (back to the UAV)

// Space with nothing in it: the calibration legs are the planner's own trajectories, flown in
// the open.
class OpenSpace final : public CollisionChecker {
 public:
  explicit OpenSpace(double radius_m) : radius_m_(radius_m) {}
  bool IsFree(const Vec3&) const override { return true; }
  bool IsLikelyFree(const Vec3&) const override { return true; }
  double Clearance(const Vec3&) const override { return kFar_m; }
  double ClearanceAndGradient(const Vec3&, Vec3* gradient_W) const override {
    gradient_W->setZero();
    return kFar_m;
  }
  double UnknownShare(const Vec3&) const override { return 0.0; }
  const Aabb& bounds() const override { return bounds_; }
  double radius_m() const override { return radius_m_; }
  double required_clearance_m() const override { return radius_m_; }
  double required_known_depth_m() const override { return 0.0; }
  void NotKnownFreeNear(const Vec3&, double, std::vector<Vec3>*) const override {}
  double voxel_m() const override { return 1.0; }

 private:
  static constexpr double kFar_m = 1e3;
  double radius_m_;
  Aabb bounds_{Vec3::Constant(-kFar_m), Vec3::Constant(kFar_m)};
};

// Calibration legs: straight distances and turns in yaw the planner is asked to fly from rest.
constexpr double kCalibrationLengths_m[] = {0.5, 1.0, 2.0, 3.0, 4.5, 6.0, 8.0, 11.0, 15.0};
constexpr double kCalibrationTurns_rad[] = {0.0, 0.5 * M_PI, M_PI};

// The model refits in new conditions once the wind has moved this far, m/s, or the mass by
// this share: about a tenth of a leg's energy in the reference quad's drag and hover power.
constexpr double kRecalibrateWind_mps = 1.0;
constexpr double kRecalibrateMass = 0.05;

double YawChange(double from_rad, double to_rad) { return std::abs(WrapAngle(to_rad - from_rad)); }

// The wind along the straight line from a to b, at its middle (0 for a null leg).
double Tailwind(const FlightConditions& c, const Vec3& a_W, const Vec3& b_W) {
  const Vec3 d = b_W - a_W;
  const double n = d.norm();
  return n > 0.0 ? c.WindAt(0.5 * (a_W + b_W)).dot(d) / n : 0.0;
}

bool Moved(const FlightConditions& from, const FlightConditions& to, double model_mass_kg) {
  const double m0 = from.mass_kg.value_or(model_mass_kg), m1 = to.mass_kg.value_or(model_mass_kg);
  return (to.wind_W_mps - from.wind_W_mps).norm() > kRecalibrateWind_mps ||
         std::abs(m1 - m0) > kRecalibrateMass * m0;
}

}  // namespace

// Legs from rest in the open, flown by the full estimator in `conditions`: along +x in still
// air; in a wind, downwind, upwind and across it both ways, so that the fit sees the wind along
// a leg.
void DecisionMaker::Calibrate(const FlightConditions& conditions, TourContext* ctx) const {
  const OpenSpace open(quad_.collision_radius_m);
  const Vec3 from(0.0, 0.0, 1.0);
  std::vector<Vec3> directions = {Vec3::UnitX()};
  const Vec3 w(conditions.wind_W_mps.x(), conditions.wind_W_mps.y(), 0.0);
  if (w.norm() > 0.0) {
    const Vec3 along = w.normalized(), across(-along.y(), along.x(), 0.0);
    directions = {along, -along, across, -across};
  }
  for (const Vec3& dir : directions) {
    for (double length : kCalibrationLengths_m) {
      for (double turn : kCalibrationTurns_rad) {
        FlatState start;
        start.p_W = from;
        const Vec3 to = from + length * dir;
        const PlanResult r = planner_->Plan(open, GlobalPlanRequest{start, to, turn});
        if (r.status != PlanStatus::kOk) continue;
        const EnergyEstimate e =
            estimator_.Estimate(HoverState(quad_, from, 0.0), r.trajectory,
                                std::numeric_limits<double>::infinity(), conditions);
        if (e.diverged) continue;
        ctx->model.Add({{length, turn, Tailwind(conditions, from, to)}, e.duration_s, e.energy_j},
                       /*score=*/false);
      }
    }
  }
  ctx->model.Fit();
  ctx->calibrated = true;
  ctx->calibrated_in = conditions;
}

// Every leg's features (free path length, yaw change) between the plan's points and its cost
// by the leg model; never back to the UAV, nothing on from home.
void DecisionMaker::PriceLegs(const CollisionChecker& free_space, const std::vector<double>& yaws,
                              TourObjective objective, const FlightConditions& conditions,
                              TourContext& ctx, TourPlan* plan) const {
  const TourParams& T = params_.tour;
  const size_t n = plan->points_W.size();
  // Free path lengths are symmetric: between each pair once, over one lattice of cells tested
  // once, those of earlier decisions reused while still free, long ones joined through nearer
  // tour points (PairLengths).
  FreePathLengths paths(free_space, T.grid_m, T.max_expansions, T.search_weight, &ctx.lattice);
  ctx.paths.NextDecision();
  const std::vector<std::vector<double>> length =
      PairLengths(ctx.paths, paths, plan->points_W, T.join_paths);
  plan->features.assign(n, std::vector<LegFeatures>(n));
  plan->cost.assign(n, std::vector<double>(n, kNever));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j)
      plan->features[i][j] = {length[i][j], YawChange(yaws[i], yaws[j]),
                              Tailwind(conditions, plan->points_W[i], plan->points_W[j])};
  }
  ctx.paths.Retain(plan->points_W);
  plan->paths_reused = ctx.paths.reused();
  plan->paths_searched = ctx.paths.searched();
  plan->paths_joined = ctx.paths.joined();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 1; j < n; ++j) {  // never back to the UAV
      if (i != j && !(plan->home && static_cast<int>(i) == *plan->home)) {
        plan->cost[i][j] = ctx.model.Cost(plan->features[i][j], objective);
      }
    }
  }
}

std::vector<DecisionMaker::Pick> DecisionMaker::PlanTour(
    const CollisionChecker& free_space, std::vector<Pick> picks, const FlatState& reference,
    const EnergyBudget* budget, TourObjective objective, const FlightConditions& conditions,
    TourContext& ctx, RandomStream& rng, TourPlan* plan) const {
  const TourParams& T = params_.tour;
  if (!ctx.calibrated) {
    Calibrate(conditions, &ctx);
    ctx.paths = PathLengthCache(T.path_max_age);
  } else if (Moved(ctx.calibrated_in, conditions, quad_.mass_kg)) {
    // The estimates have moved: the legs flown so far were priced in other conditions.
    ctx.model.Clear();
    Calibrate(conditions, &ctx);
  }
  const Stopwatch sw;
  plan->objective = objective;
  std::vector<double> yaws = {reference.yaw_rad};
  plan->points_W = {reference.p_W};
  for (const Pick& p : picks) {
    plan->points_W.push_back(p.second.front().p_W);
    yaws.push_back(p.second.front().yaw_rad);
  }
  if (budget != nullptr) {
    plan->home = static_cast<int>(plan->points_W.size());
    plan->points_W.push_back(budget->home_W);
    yaws.push_back(budget->home_yaw_rad);
  }
  PriceLegs(free_space, yaws, objective, conditions, ctx, plan);
  const size_t n = plan->points_W.size();
  // The whole tour, then the first legs worth planning: its own first, then the cheapest to
  // reach, top_k in all.
  const OpenTour whole = SolveOpenTour(plan->cost, 0, plan->home, T.exact_up_to, T.restarts, rng);
  plan->exact = whole.exact;
  std::vector<int> first;
  if (whole.order.size() > 1 && whole.order[1] != plan->home.value_or(-1)) {
    first.push_back(whole.order[1]);
  }
  std::vector<int> by_cost(picks.size());
  std::iota(by_cost.begin(), by_cost.end(), 1);
  std::stable_sort(by_cost.begin(), by_cost.end(), [&](int a, int b) {
    return plan->cost[0][static_cast<size_t>(a)] < plan->cost[0][static_cast<size_t>(b)];
  });
  for (int f : by_cost) {
    if (static_cast<int>(first.size()) >= params_.top_k) break;
    if (std::find(first.begin(), first.end(), f) == first.end()) first.push_back(f);
  }
  // The rest of the tour from each first leg's end, over every tour point but the UAV.
  std::vector<int> others;  // tour nodes without the UAV; sub-problem index -> node
  for (size_t i = 1; i < n; ++i) others.push_back(static_cast<int>(i));
  std::vector<std::vector<double>> sub(others.size(), std::vector<double>(others.size()));
  for (size_t a = 0; a < others.size(); ++a)
    for (size_t b = 0; b < others.size(); ++b)
      sub[a][b] = plan->cost[static_cast<size_t>(others[a])][static_cast<size_t>(others[b])];
  const std::optional<int> sub_home =
      plan->home ? std::optional<int>(static_cast<int>(others.size()) - 1) : std::nullopt;
  std::vector<Pick> chosen;
  for (int f : first) {
    OpenTour t = SolveOpenTour(sub, f - 1, sub_home, T.exact_up_to, T.restarts, rng);
    for (int& node : t.order) node = others[static_cast<size_t>(node)];
    plan->first.push_back(f);
    plan->rest.push_back(std::move(t));
    chosen.push_back(std::move(picks[static_cast<size_t>(f - 1)]));
  }
  plan->solve_ms = sw.ElapsedMs();
  return chosen;
}

// Each planned candidate's first leg, estimated in full, scores the leg model and refits it;
// the rest of its tour is what the model priced before.
void DecisionMaker::CostTours(const TourPlan& plan, TourContext& ctx, Decision* d) const {
  for (size_t i = 0; i < d->candidates.size(); ++i) {
    Candidate& c = d->candidates[i];
    c.tour_rest_cost = plan.rest[i].cost;
    if (c.status != PlanStatus::kOk || c.energy.diverged) continue;
    const LegFeatures& f = plan.features[0][static_cast<size_t>(plan.first[i])];
    ctx.model.Add({f, c.energy.duration_s, c.energy.energy_j}, /*score=*/true);
  }
  ctx.model.Fit();
}

TourSummary DecisionMaker::SummarizeTour(const TourPlan& plan, size_t chosen, const Decision& d,
                                         const TourContext& ctx, const EnergyBudget* budget) const {
  TourSummary s;
  s.objective = plan.objective;
  s.exact = plan.exact;
  s.solve_ms = plan.solve_ms;
  s.paths_reused = plan.paths_reused;
  s.paths_searched = plan.paths_searched;
  s.paths_joined = plan.paths_joined;
  s.surrogate_error = ctx.model.mean_relative_error();
  s.surrogate_samples = ctx.model.samples();
  const Candidate& c = d.candidates[chosen];
  const OpenTour& rest = plan.rest[chosen];
  s.points_W = {plan.points_W[0]};
  s.leg_costs.push_back(plan.objective == TourObjective::kTime ? c.energy.duration_s
                                                               : c.energy.energy_j);
  for (size_t k = 0; k < rest.order.size(); ++k) {
    s.points_W.push_back(plan.points_W[static_cast<size_t>(rest.order[k])]);
    if (k > 0) {
      s.leg_costs.push_back(
          plan.cost[static_cast<size_t>(rest.order[k - 1])][static_cast<size_t>(rest.order[k])]);
    }
  }
  s.cost = std::accumulate(s.leg_costs.begin(), s.leg_costs.end(), 0.0);
  s.affordable_points = s.points_W.size();
  if (budget == nullptr || !plan.home) return s;
  // Along the tour, the points from which the way home still fits, by the leg model's energy.
  double energy_j = c.energy.energy_j, duration_s = c.energy.duration_s;
  const size_t home = static_cast<size_t>(*plan.home);
  for (size_t k = 0; k < rest.order.size(); ++k) {
    const size_t node = static_cast<size_t>(rest.order[k]);
    if (k > 0) {
      const LegFeatures& f = plan.features[static_cast<size_t>(rest.order[k - 1])][node];
      energy_j += ctx.model.Energy_j(f);
      duration_s += ctx.model.Duration_s(f);
    }
    if (node == home) break;
    const LegFeatures& back = plan.features[node][home];
    const double need_j =
        budget->safety_factor *
        (budget->cells_j(energy_j, duration_s) +
         budget->cells_j(ctx.model.Energy_j(back), ctx.model.Duration_s(back)) + budget->landing_j);
    if (need_j > budget->available_j) {
      s.affordable_points = k + 1;  // the UAV's position and the points before this one
      break;
    }
  }
  return s;
}

}  // namespace eaae
