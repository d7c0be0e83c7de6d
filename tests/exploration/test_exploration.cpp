#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <optional>
#include <set>

#include "eaae/core/error.hpp"
#include "eaae/exploration/clustering.hpp"
#include "eaae/exploration/decision.hpp"
#include "eaae/exploration/policies.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/planning/kinodynamic_planner.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae {
namespace {

std::vector<Vec3> Blob(RandomStream& rng, const Vec3& c, double r, int n) {
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i)
    out.push_back(c + Vec3(rng.Uniform(-r, r), rng.Uniform(-r, r), rng.Uniform(-r, r)));
  return out;
}

TEST(DivisiveKMeans, EveryClusterWithinTheCutoffNoPointLostOrDuplicated) {
  RandomStream rng(3, "points");
  std::vector<Vec3> pts;
  for (int b = 0; b < 6; ++b) {
    const auto blob = Blob(rng, Vec3(4.0 * b, (b % 2) * 3.0, 1.0), 1.5, 300);
    pts.insert(pts.end(), blob.begin(), blob.end());
  }
  // and a long line of frontier, as along a wall
  for (int i = 0; i < 400; ++i) pts.emplace_back(-5.0, -10.0 + 0.05 * i, 1.0);
  std::vector<std::int64_t> ids(pts.size());
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
  ClusteringParams p;
  ASSERT_NEAR(ClusteringParams::CutoffFor(1.0, 5.0), 2.7315, 1e-4);
  RandomStream crng(1, "clustering");
  const auto clusters = DivisiveKMeans(pts, ids, p, crng);
  std::set<std::int64_t> seen;
  size_t total = 0;
  for (const auto& c : clusters) {
    EXPECT_LE(c.radius_m, p.max_radius_m + 1e-12);
    double r = 0.0;
    for (const Vec3& q : c.points_W) r = std::max(r, (q - c.centroid_W).norm());
    EXPECT_NEAR(r, c.radius_m, 1e-9);
    for (std::int64_t v : c.voxels) seen.insert(v);
    total += c.size();
  }
  EXPECT_EQ(total, pts.size());
  EXPECT_EQ(seen.size(), pts.size());
  for (size_t i = 1; i < clusters.size(); ++i)
    EXPECT_GE(clusters[i - 1].size(), clusters[i].size());
  // Deterministic for a seed.
  RandomStream again(1, "clustering");
  const auto clusters2 = DivisiveKMeans(pts, ids, p, again);
  ASSERT_EQ(clusters2.size(), clusters.size());
  for (size_t i = 0; i < clusters.size(); ++i) EXPECT_EQ(clusters2[i].voxels, clusters[i].voxels);
}

TEST(DivisiveKMeans, ASetThatFitsOneViewIsNotSplit) {
  RandomStream rng(4, "points");
  const auto pts = Blob(rng, Vec3(1, 2, 1), 1.5, 500);  // radius at most 1.5 * sqrt(3) = 2.6 < 2.73
  std::vector<std::int64_t> ids(pts.size(), 0);
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
  RandomStream crng(1, "clustering");
  EXPECT_EQ(DivisiveKMeans(pts, ids, ClusteringParams{}, crng).size(), 1u);
  EXPECT_TRUE(DivisiveKMeans({}, {}, ClusteringParams{}, crng).empty());
}

TEST(Policies, EachChoosesByItsRuleAmongPlannedCandidates) {
  std::vector<CandidateSummary> c(4);
  c[0] = {Vec3(5, 0, 1), 900, 400.0, 4.0, true};
  c[1] = {Vec3(1, 0, 1), 300, 350.0, 3.0, true};     // nearest
  c[2] = {Vec3(3, 3, 1), 500, 200.0, 2.5, true};     // least energy
  c[3] = {Vec3(0.5, 0, 1), 2000, 10.0, 1.0, false};  // not planned: never chosen
  const Vec3 uav(0, 0, 1);
  EXPECT_EQ(MakePolicy("eaae")->Choose(c, uav), 2u);
  EXPECT_EQ(MakePolicy("nearest")->Choose(c, uav), 1u);
  EXPECT_EQ(MakePolicy("classic")->Choose(c, uav), 0u);
  EXPECT_EQ(MakePolicy("eaae-gain")->Choose(c, uav), 2u);  // 2.5 voxels/J against 2.25 and 0.86
  for (auto& x : c) x.planned = false;
  EXPECT_FALSE(MakePolicy("eaae")->Choose(c, uav).has_value());
  EXPECT_THROW(MakePolicy("random"), ParameterError);
}

TEST(Viewpoints, FeasibilityFilterAndYawTowardTheCentroid) {
  auto map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-5, -5, 0), Vec3(5, 5, 3)});
  const GridGeometry& g = map->geometry();
  for (std::int64_t i = 0; i < g.size(); ++i) map->SetLogOdds(i, -2.0f);
  FrontierCluster c;
  c.centroid_W = Vec3(2.0, 0.0, 1.5);
  for (int i = 0; i < 20; ++i) c.points_W.push_back(c.centroid_W + Vec3(0, 0.05 * i - 0.5, 0));
  c.voxels.assign(20, 0);
  EXPECT_TRUE(ClusterFeasible(*map, c, 0.3));
  map->SetLogOdds(*g.IndexOf(Vec3(2.15, 0.05, 1.55)), 2.0f);
  EXPECT_FALSE(ClusterFeasible(*map, c, 0.3));
  Esdf esdf(g, EsdfParams{});
  esdf.Recompute(*map);
  const MapCollisionChecker free_space(*map, esdf, 0.25);
  const auto vps = SampleViewpoints(*map, free_space, c, Vec3(0, 0, 1.5), ViewpointParams{});
  ASSERT_FALSE(vps.empty());
  for (const Viewpoint& v : vps) {
    EXPECT_TRUE(free_space.IsFree(v.p_W));
    const Vec3 d = c.centroid_W - v.p_W;
    EXPECT_NEAR(WrapAngle(v.yaw_rad - std::atan2(d.y(), d.x())), 0.0, 1e-9);
    EXPECT_GT(v.visible, 0);
  }
  for (size_t i = 1; i < vps.size(); ++i) EXPECT_GE(vps[i - 1].visible, vps[i].visible);
}

TEST(DecisionMaker, AClusterSpanningAWallIsSplitNotLost) {
  // Frontier seen on both sides of a thin wall (a room through a doorway and the corridor before
  // it): one cluster of 200 voxels by the view cut-off, its centroid inside the wall, which the
  // feasibility filter rejects. Split again, each side is a goal of its own.
  auto map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-4, -4, 0), Vec3(4, 4, 3)});
  const GridGeometry& g = map->geometry();
  const Aabb wall{Vec3(-0.1, -3, 0), Vec3(0.1, 3, 3)};
  std::vector<std::int64_t> frontier;
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Vec3 c = g.Center(i);
    map->SetLogOdds(i, wall.Contains(c) ? 3.5f : -2.0f);
    const bool patch = std::abs(std::abs(c.x()) - 0.65) < 0.01 && std::abs(c.y()) < 0.5 &&
                       c.z() > 1.0 && c.z() < 2.0;
    if (patch) frontier.push_back(i);
  }
  ASSERT_EQ(frontier.size(), 200u);
  Esdf esdf(g, EsdfParams{});
  esdf.Recompute(*map);
  const QuadrotorParams quad;
  const DecisionMaker maker(DecisionParams{}, quad);
  QuadState uav;
  uav.p_WB = Vec3(2.5, 0, 1.5);
  uav.omega_radps.setConstant(quad.HoverOmega());
  FlatState ref;
  ref.p_W = uav.p_WB;
  RandomStream rng(1, "clustering");
  const Decision d = maker.Decide(*map, frontier, esdf, uav, ref, *MakePolicy("eaae"), rng);
  EXPECT_EQ(d.clusters, 1u);
  ASSERT_EQ(d.status, DecisionStatus::kOk) << ToString(d.status);
  EXPECT_EQ(d.feasible_clusters, 2u);
  for (const Candidate& c : d.candidates) {
    EXPECT_NEAR(std::abs(c.centroid_W.x()), 0.65, 0.01);
    EXPECT_EQ(c.cluster_size, 100u);
  }
}

TEST(DecisionMaker, ARefusedClusterBesideExplorableSpaceIsAGoalWhenNoOtherIs) {
  // Frontier on a desk's top (an occupied slab 0.7-0.8 m up): the centroid lies 0.05 m above
  // occupied voxels, so the paper's filter refuses the cluster, and it is too small to split.
  auto map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-4, -4, 0), Vec3(4, 4, 3)});
  const GridGeometry& g = map->geometry();
  const Aabb desk{Vec3(-0.8, -0.4, 0.7), Vec3(0.8, 0.4, 0.8)};
  std::vector<std::int64_t> frontier;
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Vec3 c = g.Center(i);
    map->SetLogOdds(i, desk.Contains(c) ? 3.5f : -2.0f);
    if (std::abs(c.z() - 0.85) < 0.01 && std::abs(c.x()) < 0.3 && std::abs(c.y()) < 0.3) {
      frontier.push_back(i);
    }
  }
  ASSERT_EQ(frontier.size(), 36u);
  Esdf esdf(g, EsdfParams{});
  esdf.Recompute(*map);
  const QuadrotorParams quad;
  QuadState uav = HoverState(quad, Vec3(2.5, 0, 1.5), 0.0);
  FlatState ref;
  ref.p_W = uav.p_WB;
  const auto decide = [&](const DecisionParams& params, const ClusterFilter& worth_a_look) {
    RandomStream rng(1, "clustering");
    return DecisionMaker(params, quad)
        .Decide(*map, frontier, esdf, uav, ref, *MakePolicy("eaae"), rng, nullptr, nullptr, {},
                worth_a_look);
  };
  const ClusterFilter yes = [](std::span<const std::int64_t>) { return true; };
  const ClusterFilter no = [](std::span<const std::int64_t>) { return false; };
  // The paper's decision: nothing feasible.
  EXPECT_EQ(decide(DecisionParams{}, {}).status, DecisionStatus::kNoFeasibleCluster);
  EXPECT_EQ(decide(DecisionParams{}, no).status, DecisionStatus::kNoFeasibleCluster);
  DecisionParams off;
  off.look_at_refused_clusters = false;
  EXPECT_EQ(decide(off, yes).status, DecisionStatus::kNoFeasibleCluster);
  const Decision d = decide(DecisionParams{}, yes);
  ASSERT_EQ(d.status, DecisionStatus::kOk) << ToString(d.status);
  EXPECT_TRUE(d.past_filter);
  ASSERT_EQ(d.candidates.size(), 1u);
  const Candidate& c = d.candidates[*d.chosen];
  EXPECT_EQ(c.cluster_size, 36u);
  EXPECT_NEAR(c.centroid_W.z(), 0.85, 1e-9);
  EXPECT_GT(c.viewpoint.visible, 0);
}

// The pillars world mapped by a full yaw sweep at its start, as `eaae decide` maps it.
struct SweptPillarsStart {
  World world{io::LoadWorldSpec("pillars")};
  std::unique_ptr<OccupancyMap> map = MakeOccupancyMap(MapParams{}, world.bounds());
  FrontierSet frontiers{map->geometry()};
  Esdf esdf{map->geometry(), EsdfParams{}};
  QuadrotorParams quad;
  QuadState uav = HoverState(quad, world.start_p_W(), 0.0);  // hovering at the start
  FlatState ref;                                             ///< at rest there
  SweptPillarsStart() {
    ref.p_W = uav.p_WB;
    const DepthCamera cam{CameraParams{}};
    RandomStream srng(1, "sensor");
    ScanUpdate u0;
    map->MarkFree(world.start_p_W(), 1.0, &u0);
    frontiers.Update(*map, u0.changed);
    esdf.Update(*map, u0);
    for (int k = 0; k < 72; ++k) {
      const DepthFrame f =
          cam.Capture(world, world.start_p_W(), YawAttitude(2 * M_PI * k / 72), srng);
      ScanUpdate u;
      map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &u);
      frontiers.Update(*map, u.changed);
      esdf.Update(*map, u);
    }
  }
};

TEST(DecisionMaker, RetiredClustersAreLeftOutBeforeThePicking) {
  // The cluster filter (mission.retire_unexplorable_clusters): clusters it refuses never
  // become candidates; one that keeps every cluster decides as no filter does.
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  [[maybe_unused]] const auto& ref = swept.ref;
  const DecisionMaker maker(DecisionParams{}, quad);
  const auto policy = MakePolicy("eaae");
  auto decide = [&](const ClusterFilter& filter) {
    RandomStream rng(1, "clustering");
    return maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng, nullptr, nullptr,
                        filter);
  };
  const Decision all = decide({});
  ASSERT_EQ(all.status, DecisionStatus::kOk);
  const Decision kept = decide([](std::span<const std::int64_t>) { return true; });
  EXPECT_EQ(kept.clusters, all.clusters);
  EXPECT_EQ(kept.chosen, all.chosen);
  EXPECT_EQ(decide([](std::span<const std::int64_t>) { return false; }).status,
            DecisionStatus::kNoFeasibleCluster);
  // Refusing the chosen candidate's cluster: it is never a candidate again.
  const Vec3 chosen_W = all.candidates[*all.chosen].centroid_W;
  const Decision without = decide([&](std::span<const std::int64_t> voxels) {
    Vec3 sum = Vec3::Zero();
    for (std::int64_t i : voxels) sum += map->geometry().Center(i);
    return (sum / static_cast<double>(voxels.size()) - chosen_W).norm() > 1e-6;
  });
  EXPECT_EQ(without.clusters, all.clusters - 1);
  for (const Candidate& c : without.candidates) EXPECT_GT((c.centroid_W - chosen_W).norm(), 1e-6);
}

TEST(DecisionMaker, PillarsStartGivesPlannedCandidatesAndEachPolicyItsOwnChoice) {
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  [[maybe_unused]] const auto& ref = swept.ref;
  const DecisionMaker maker(DecisionParams{}, quad);
  for (const std::string name : {"eaae", "nearest", "classic"}) {
    RandomStream rng(1, "clustering");
    const auto policy = MakePolicy(name);
    const Decision d = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng);
    ASSERT_EQ(d.status, DecisionStatus::kOk) << ToString(d.status);
    ASSERT_GE(d.candidates.size(), 3u);
    ASSERT_TRUE(d.chosen.has_value());
    const Candidate& chosen = d.candidates[*d.chosen];
    for (const Candidate& c : d.candidates) {
      if (c.status != PlanStatus::kOk) continue;
      EXPECT_GT(c.energy.energy_j, 0.0);
      if (name == "eaae") {
        EXPECT_LE(chosen.energy.energy_j, c.energy.energy_j);
      }
      if (name == "nearest") {
        EXPECT_LE((chosen.centroid_W - uav.p_WB).norm(), (c.centroid_W - uav.p_WB).norm());
      }
      if (name == "classic") {
        EXPECT_GE(chosen.cluster_size, c.cluster_size);
      }
    }
  }
}

// The decision's anytime budget: once it is spent, the first candidate planned is kept and the
// searches after it end timed out; the decision chooses from what it has. Without one planned,
// a spent budget stops nothing.
TEST(DecisionMaker, ASpentBudgetKeepsTheNearestPlannedCandidateAndTimesOutTheRest) {
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  DecisionParams params;
  params.threads = 1;  // one search at a time
  const DecisionMaker maker(params, quad);
  const auto policy = MakePolicy("eaae");
  // Planned from 0.8 m toward the last candidate's viewpoint, so that the nearest viewpoint is
  // not the first candidate's: with a budget the candidates are searched nearest first.
  FlatState ref = swept.ref;
  {
    RandomStream rng(1, "clustering");
    const Decision first = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng);
    ASSERT_GE(first.candidates.size(), 3u);
    ref.p_W += 0.8 * (first.candidates.back().viewpoint.p_W - ref.p_W).normalized();
  }
  RandomStream rng1(1, "clustering"), rng2(1, "clustering");
  const Decision all = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng1);
  PlanControl spent;
  spent.budget_spent = [] { return true; };
  const Decision d = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng2, nullptr,
                                  nullptr, {}, {}, spent);
  ASSERT_EQ(d.candidates.size(), all.candidates.size());
  // Each candidate planned at its first viewpoint without the budget, so `viewpoint` is the one
  // the order reads.
  std::vector<size_t> order(all.candidates.size());
  for (size_t i = 0; i < order.size(); ++i) {
    ASSERT_EQ(all.candidates[i].status, PlanStatus::kOk) << i;
    ASSERT_EQ(all.candidates[i].plan_work.tries, 1) << i;
    order[i] = i;
  }
  const auto away = [&](size_t i) { return (all.candidates[i].viewpoint.p_W - ref.p_W).norm(); };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return away(a) < away(b); });
  ASSERT_NE(order.front(), 0u);  // else the order would not be what this tests
  const size_t nearest = order.front();
  for (size_t i = 0; i < d.candidates.size(); ++i) {
    EXPECT_EQ(d.candidates[i].status, i == nearest ? PlanStatus::kOk : PlanStatus::kTimedOut) << i;
  }
  ASSERT_TRUE(d.chosen.has_value());
  EXPECT_EQ(*d.chosen, nearest);
  EXPECT_EQ(d.candidates[nearest].energy.energy_j, all.candidates[nearest].energy.energy_j);
}

// The decision's deadline ends every search still running, planned or not, and says so in the
// candidates' planner work; a budget alone would have let them run.
TEST(DecisionMaker, APassedDeadlineEndsEverySearchAndMarksThem) {
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  [[maybe_unused]] const auto& ref = swept.ref;
  DecisionParams params;
  params.threads = 1;  // the candidates in order
  const DecisionMaker maker(params, quad);
  const auto policy = MakePolicy("eaae");
  RandomStream rng1(1, "clustering");
  const Decision all = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng1);
  ASSERT_GE(all.candidates.size(), 2u);
  std::atomic<bool> passed{false};
  PlanControl late;
  late.deadline_passed = [&passed] { return passed.load(); };
  RandomStream rng2(1, "clustering");
  const Decision d = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng2, nullptr,
                                  nullptr, {}, {}, late);
  // Before it passes: every search as without one, none marked.
  ASSERT_EQ(d.candidates.size(), all.candidates.size());
  for (size_t i = 0; i < d.candidates.size(); ++i) {
    EXPECT_EQ(d.candidates[i].status, all.candidates[i].status) << i;
    EXPECT_FALSE(d.candidates[i].plan_work.ended_at_deadline) << i;
  }
  EXPECT_EQ(d.chosen, all.chosen);
  passed = true;
  RandomStream rng3(1, "clustering");
  const Decision over = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng3,
                                     nullptr, nullptr, {}, {}, late);
  ASSERT_EQ(over.candidates.size(), all.candidates.size());
  for (const Candidate& c : over.candidates) {
    EXPECT_EQ(c.status, PlanStatus::kTimedOut);
    EXPECT_TRUE(c.plan_work.ended_at_deadline);
  }
  EXPECT_EQ(over.status, DecisionStatus::kNoPlan);
  EXPECT_FALSE(over.chosen.has_value());
}

// A tour policy's leg model: calibrated in the first decision's conditions, kept while the
// estimates move less than 1 m/s of wind and 5 % of mass, refitted once they move more; in
// the wind its legs upwind cost more than downwind.
TEST(DecisionMaker, TheTourRefitsItsLegModelOnceTheEstimatesMove) {
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  [[maybe_unused]] const auto& ref = swept.ref;
  const DecisionMaker maker(DecisionParams{}, quad);
  const auto policy = MakePolicy("eaae-tour");
  DecisionContext ctx;
  const auto decide = [&](const FlightConditions& c) {
    ctx.conditions = c;
    RandomStream rng(1, "clustering");
    const Decision d =
        maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng, nullptr, &ctx);
    ASSERT_EQ(d.status, DecisionStatus::kOk) << ToString(d.status);
  };
  const LegFeatures upwind{6.0, 0.0, -3.0}, downwind{6.0, 0.0, 3.0};
  decide(FlightConditions{});
  ASSERT_TRUE(ctx.tour.calibrated);
  EXPECT_EQ(ctx.tour.calibrated_in.wind_W_mps, Vec3::Zero());
  const double still_j = ctx.tour.model.Energy_j({6.0, 0.0, 0.0});
  // Still air: the fit has no wind term, so the wind along a leg changes nothing.
  EXPECT_EQ(ctx.tour.model.Energy_j(upwind), ctx.tour.model.Energy_j(downwind));
  // Moved less than the thresholds: the same calibration.
  decide(FlightConditions{quad.mass_kg * 1.03, Vec3(0.8, 0.0, 0.0), {}});
  EXPECT_EQ(ctx.tour.calibrated_in.wind_W_mps, Vec3::Zero());
  EXPECT_FALSE(ctx.tour.calibrated_in.mass_kg.has_value());
  // 3 m/s of wind: refitted in it, upwind legs dearer than downwind ones.
  decide(FlightConditions{std::nullopt, Vec3(3.0, 0.0, 0.0), {}});
  EXPECT_EQ(ctx.tour.calibrated_in.wind_W_mps, Vec3(3.0, 0.0, 0.0));
  EXPECT_GT(ctx.tour.model.Energy_j(upwind), 1.02 * ctx.tour.model.Energy_j(downwind));
  // 20 % heavier, the same wind: refitted again, every leg dearer (hover power ~ m^1.5).
  decide(FlightConditions{quad.mass_kg * 1.2, Vec3(3.0, 0.0, 0.0), {}});
  ASSERT_TRUE(ctx.tour.calibrated_in.mass_kg.has_value());
  EXPECT_NEAR(*ctx.tour.calibrated_in.mass_kg, quad.mass_kg * 1.2, 1e-12);
  EXPECT_GT(ctx.tour.model.Energy_j({6.0, 0.0, 0.0}), 1.15 * still_j);
}

// Speed variants: each candidate whose trajectory flies faster than a variant's limit is planned
// again under it, to the same viewpoint, and flies no faster; the base candidates are the same
// as without variants. In still air on the model, hover power dominates, so a slower flight of
// the same leg costs more energy, and the least-energy rule keeps the planner's own speed.
TEST(DecisionMaker, SpeedVariantsArePlannedUnderTheirLimitsAndSlowerCostsMoreInStillAir) {
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  [[maybe_unused]] const auto& ref = swept.ref;
  DecisionParams with;
  with.speed_variants_mps = Vec3(2.0, 3.5, 0.0);
  const DecisionMaker base_maker(DecisionParams{}, quad), variant_maker(with, quad);
  RandomStream rng1(1, "clustering"), rng2(1, "clustering");
  const auto policy = MakePolicy("eaae");
  const Decision base = base_maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng1);
  const Decision d = variant_maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng2);
  ASSERT_EQ(d.status, DecisionStatus::kOk) << ToString(d.status);
  ASSERT_GT(d.candidates.size(), base.candidates.size());
  int variants = 0;
  for (size_t i = 0; i < d.candidates.size(); ++i) {
    const Candidate& c = d.candidates[i];
    if (i < base.candidates.size()) {
      EXPECT_EQ(c.speed_limit_mps, 0.0);
      EXPECT_EQ(c.energy.energy_j, base.candidates[i].energy.energy_j);
      continue;
    }
    ++variants;
    ASSERT_GT(c.speed_limit_mps, 0.0);
    if (c.status != PlanStatus::kOk) continue;
    EXPECT_LE(c.max_speed_mps, c.speed_limit_mps * 1.001);
    // Its base: the same viewpoint at the planner's own speed, faster than this limit.
    bool found = false;
    for (size_t j = 0; j < base.candidates.size(); ++j) {
      const Candidate& b = d.candidates[j];
      if (b.viewpoint.p_W != c.viewpoint.p_W) continue;
      found = true;
      EXPECT_GT(b.max_speed_mps, c.speed_limit_mps);
      EXPECT_GT(c.energy.duration_s, b.energy.duration_s);
      EXPECT_GT(c.energy.energy_j, b.energy.energy_j);
    }
    EXPECT_TRUE(found);
  }
  EXPECT_GT(variants, 0);
  EXPECT_EQ(*d.chosen, *base.chosen);
  // A variant at or above the planner's own limit is refused by name.
  DecisionParams bad;
  bad.speed_variants_mps = Vec3(bad.planner.max_speed_mps, 0.0, 0.0);
  EXPECT_THROW(DecisionMaker(bad, quad), ParameterError);
}

// The battery's check of a decision, against its own parts: with the cells' energy equal to
// the rotors' and no margin, a candidate needs exactly its predicted energy there plus the way
// home planned and flown offline from its viewpoint; a budget of that need fits it, a joule
// less does not, and with none fitting the decision is kBatteryLow.
TEST(DecisionMaker, BatteryBudgetNeedsTheTripPlusTheWayHome) {
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  [[maybe_unused]] const auto& ref = swept.ref;
  const DecisionMaker maker(DecisionParams{}, quad);
  EnergyBudget budget;
  budget.home_W = world.start_p_W();
  budget.available_j = 1e9;
  budget.cells_j = [](double rotor_j, double) { return rotor_j; };
  auto decide = [&](const EnergyBudget& b) {
    RandomStream rng(1, "clustering");
    return maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *MakePolicy("eaae"), rng, &b);
  };
  const Decision all = decide(budget);
  ASSERT_EQ(all.status, DecisionStatus::kOk) << ToString(all.status);
  const MapCollisionChecker free_space(*map, esdf, quad.collision_radius_m,
                                       DecisionParams{}.clearance_margin_m);
  double least_need = 1e18;
  for (const Candidate& c : all.candidates) {
    if (c.status != PlanStatus::kOk) continue;
    ASSERT_TRUE(c.fits_battery) << c.dropped_for;
    FlatState at;
    at.p_W = c.viewpoint.p_W;
    at.yaw_rad = c.viewpoint.yaw_rad;
    at.t_s = c.trajectory.EndTime();
    QuadState hover;
    hover.p_WB = c.viewpoint.p_W;
    hover.q_WB = YawAttitude(c.viewpoint.yaw_rad);
    hover.omega_radps.setConstant(quad.HoverOmega());
    const auto home = maker.PlanHome(free_space, at, hover, budget.home_W, 0.0);
    ASSERT_EQ(home.status, PlanStatus::kOk);
    EXPECT_GT(home.energy_j, 100.0);  // metres from home: more than a second of hover
    EXPECT_DOUBLE_EQ(c.home_energy_j, home.energy_j);
    EXPECT_DOUBLE_EQ(c.battery_need_j, c.energy.energy_j + home.energy_j);
    least_need = std::min(least_need, c.battery_need_j);
  }
  // EAAE with a battery ranks by the trip and the way back.
  const Candidate& chosen = all.candidates[*all.chosen];
  for (const Candidate& c : all.candidates) {
    if (c.status == PlanStatus::kOk) {
      EXPECT_LE(chosen.battery_need_j, c.battery_need_j);
    }
  }
  EnergyBudget tight = budget;
  tight.available_j = least_need;
  const Decision just = decide(tight);
  ASSERT_EQ(just.status, DecisionStatus::kOk);
  EXPECT_DOUBLE_EQ(just.candidates[*just.chosen].battery_need_j, least_need);
  // A joule less than the least need of the largest clusters: the nearer ones are tried.
  tight.available_j = least_need - 1.0;
  const Decision nearer = decide(tight);
  ASSERT_GT(nearer.candidates.size(), all.candidates.size());
  for (size_t i = 0; i < all.candidates.size(); ++i) {
    const Candidate& c = nearer.candidates[i];
    if (c.status == PlanStatus::kOk) {
      EXPECT_STREQ(c.dropped_for, kDroppedForBattery);
    }
  }
  const Vec3 home_W = budget.home_W;
  auto trip_m = [&](const Candidate& c) {
    return (c.centroid_W - uav.p_WB).norm() + (home_W - c.centroid_W).norm();
  };
  for (size_t i = all.candidates.size() + 1; i < nearer.candidates.size(); ++i) {
    EXPECT_LE(trip_m(nearer.candidates[i - 1]), trip_m(nearer.candidates[i]) + 1e-9);
  }
  if (nearer.status == DecisionStatus::kOk) {
    EXPECT_GE(*nearer.chosen, all.candidates.size());
    EXPECT_LE(nearer.candidates[*nearer.chosen].battery_need_j, tight.available_j);
  } else {
    EXPECT_EQ(nearer.status, DecisionStatus::kBatteryLow);
  }
  tight.available_j = 1.0;  // less than any flight
  const Decision none = decide(tight);
  EXPECT_EQ(none.status, DecisionStatus::kBatteryLow);
  for (const Candidate& c : none.candidates) {
    if (c.status == PlanStatus::kOk) {
      EXPECT_STREQ(c.dropped_for, kDroppedForBattery);
    }
  }
}

// A teammate hovering over this UAV's home: the candidates' trajectories keep out of its ball,
// their ways home do not (flown later, when it is elsewhere), so they are planned through the
// map alone and every candidate keeps its way; in the map with the ball there is none.
TEST(DecisionMaker, WaysHomeAreNotKeptOutOfWhereATeammateIsNow) {
  const SweptPillarsStart swept;
  const auto& [world, map, frontiers, esdf, quad, uav, ref] = swept;
  const DecisionParams params;
  const DecisionMaker maker(params, quad);
  EnergyBudget budget;
  budget.home_W = world.start_p_W() + Vec3(-1.0, 0.0, 0.0);
  budget.available_j = 1e9;
  budget.cells_j = [](double rotor_j, double) { return rotor_j; };
  DecisionContext ctx;
  ctx.keep_out = {KeepOut{budget.home_W, 0.8}};
  RandomStream rng(1, "clustering");
  const Decision d = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *MakePolicy("eaae"),
                                  rng, &budget, &ctx);
  ASSERT_EQ(d.status, DecisionStatus::kOk) << ToString(d.status);
  const MapCollisionChecker free_space(*map, esdf, quad.collision_radius_m,
                                       params.clearance_margin_m);
  const KeepOutChecker with_ball(free_space, ctx.keep_out);
  int planned = 0;
  for (const Candidate& c : d.candidates) {
    if (c.status != PlanStatus::kOk) continue;
    ++planned;
    EXPECT_TRUE(c.fits_battery) << c.dropped_for;
    EXPECT_FALSE(c.home_retraced);
    FlatState at;
    at.p_W = c.viewpoint.p_W;
    at.yaw_rad = c.viewpoint.yaw_rad;
    at.t_s = c.trajectory.EndTime();
    const QuadState hover = HoverState(quad, c.viewpoint.p_W, c.viewpoint.yaw_rad);
    const auto home = maker.PlanHome(free_space, at, hover, budget.home_W, 0.0);
    ASSERT_EQ(home.status, PlanStatus::kOk);
    EXPECT_DOUBLE_EQ(c.home_energy_j, home.energy_j);
    EXPECT_NE(maker.PlanHome(with_ball, at, hover, budget.home_W, 0.0).status, PlanStatus::kOk);
    // The trip itself keeps out of the ball (checked at the planner's samples: a few cm between).
    for (double t = c.trajectory.StartTime(); t <= c.trajectory.EndTime(); t += 0.01) {
      EXPECT_GE((c.trajectory.Sample(t).p_W - budget.home_W).norm(), 0.8 - 0.05) << t;
    }
  }
  EXPECT_GT(planned, 0);
}

// The way home planned from the decision's start only (as where a viewpoint's own search runs
// out): each candidate's way home is back along its trajectory, then that plan.
class HomeOnlyFrom : public GlobalPlanner {
 public:
  HomeOnlyFrom(const PlannerParams& params, std::optional<Vec3> from_W)
      : planner_(params), from_W_(from_W) {}
  std::string name() const override { return "home-only-from"; }
  PlanResult Plan(const CollisionChecker& map, const GlobalPlanRequest& r) const override {
    if (!from_W_ || (r.start.p_W - *from_W_).norm() > 1e-9) return PlanResult{};
    return planner_.Plan(map, r);
  }

 private:
  KinodynamicPlanner planner_;
  std::optional<Vec3> from_W_;
};

TEST(DecisionMaker, WithoutAWayHomeFromTheViewpointItRetracesTheTrip) {
  const SweptPillarsStart swept;
  // Named references, not a structured binding: clang 14 cannot capture bindings in lambdas.
  [[maybe_unused]] const auto& world = swept.world;
  [[maybe_unused]] const auto& map = swept.map;
  [[maybe_unused]] const auto& frontiers = swept.frontiers;
  [[maybe_unused]] const auto& esdf = swept.esdf;
  [[maybe_unused]] const auto& quad = swept.quad;
  [[maybe_unused]] const auto& uav = swept.uav;
  [[maybe_unused]] const auto& ref = swept.ref;
  const DecisionParams params;
  EnergyBudget budget;
  budget.home_W = world.start_p_W() + Vec3(-1.0, 0.0, 0.0);
  budget.available_j = 1e9;
  budget.cells_j = [](double rotor_j, double) { return rotor_j; };
  const MapCollisionChecker free_space(*map, esdf, quad.collision_radius_m,
                                       params.clearance_margin_m);
  auto decide = [&](std::optional<Vec3> from_W) {
    const DecisionMaker maker(params, quad, nullptr,
                              std::make_shared<HomeOnlyFrom>(params.planner, from_W));
    RandomStream rng(1, "clustering");
    return maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *MakePolicy("eaae"), rng,
                        &budget);
  };
  const Decision d = decide(ref.p_W);
  ASSERT_EQ(d.status, DecisionStatus::kOk) << ToString(d.status);
  const DecisionMaker maker(params, quad);
  const auto leg = maker.PlanHome(free_space, ref, uav, budget.home_W, 0.0);
  ASSERT_EQ(leg.status, PlanStatus::kOk);
  EXPECT_GT(leg.energy_j, 100.0);
  for (const Candidate& c : d.candidates) {
    if (c.status != PlanStatus::kOk) continue;
    EXPECT_TRUE(c.home_retraced);
    EXPECT_TRUE(c.fits_battery);
    EXPECT_NEAR(c.home_energy_j, c.energy.energy_j + leg.energy_j, 1e-6 * leg.energy_j);
    EXPECT_NEAR(c.battery_need_j, 2.0 * c.energy.energy_j + leg.energy_j, 1e-6 * leg.energy_j);
  }
  // No way home from anywhere: no candidate is usable, and that is not the battery's doing.
  const Decision none = decide(std::nullopt);
  EXPECT_EQ(none.status, DecisionStatus::kNoPlan);
  for (const Candidate& c : none.candidates) {
    if (c.status == PlanStatus::kOk) {
      EXPECT_STREQ(c.dropped_for, kDroppedForNoWayHome);
    }
  }
}

}  // namespace
}  // namespace eaae
