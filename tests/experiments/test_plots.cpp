// map.png's data (the JSON the plotting script draws from).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eaae/experiments/plots.hpp"

namespace eaae {
namespace {

// map.png's data holds the tour planned at the last decision at or before the time asked for,
// the last tour when none is asked for, and no tour without one.
TEST(MapPicture, DrawsTheTourAtTheDecisionAsked) {
  auto map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(0, 0, 0), Vec3(2, 2, 1)});
  MissionResult r;
  EXPECT_FALSE(nlohmann::json::parse(MapPictureJson(*map, r, "t")).contains("tour"));
  r.tours.push_back({1.0, {Vec3(0, 0, 1), Vec3(1, 0, 1)}});
  r.tours.push_back({5.0, {Vec3(1, 1, 1), Vec3(0, 1, 1), Vec3(0, 0, 1)}});
  const auto last = nlohmann::json::parse(MapPictureJson(*map, r, "t"));
  EXPECT_EQ(last["tour"].size(), 3u);
  EXPECT_DOUBLE_EQ(last["tour_t"].get<double>(), 5.0);
  const auto early = nlohmann::json::parse(MapPictureJson(*map, r, "t", 4.9));
  EXPECT_DOUBLE_EQ(early["tour_t"].get<double>(), 1.0);
  EXPECT_EQ(early["tour"][1], nlohmann::json::parse("[1.0, 0.0]"));
  EXPECT_FALSE(nlohmann::json::parse(MapPictureJson(*map, r, "t", 0.5)).contains("tour"));
}

}  // namespace
}  // namespace eaae
