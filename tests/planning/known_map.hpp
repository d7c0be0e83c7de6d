#pragma once
// A known map for planner tests: free everywhere in a 12 x 8 x 3 m box but for the given
// occupied and unknown boxes.
#include <limits>
#include <memory>
#include <vector>

#include "eaae/planning/collision_checker.hpp"

namespace eaae::testing {

struct KnownMap {
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<MapCollisionChecker> checker;
  explicit KnownMap(const std::vector<Aabb>& obstacles, const std::vector<Aabb>& unknown = {},
                    double margin_m = 0.0) {
    map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-2, -4, 0), Vec3(10, 4, 3)});
    const GridGeometry& g = map->geometry();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const Vec3 c = g.Center(i);
      float l = -2.0f;
      for (const Aabb& b : obstacles) l = b.Contains(c) ? 3.5f : l;
      for (const Aabb& b : unknown) l = b.Contains(c) ? std::numeric_limits<float>::quiet_NaN() : l;
      map->SetLogOdds(i, l);
    }
    esdf = std::make_unique<Esdf>(g, EsdfParams{});
    esdf->Recompute(*map);
    checker = std::make_unique<MapCollisionChecker>(*map, *esdf, 0.25, margin_m);
  }
};

}  // namespace eaae::testing
