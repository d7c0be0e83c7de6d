#include <gtest/gtest.h>

#include <octomap/OcTree.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "eaae/core/random.hpp"
#include "eaae/io/map_io.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/esdf.hpp"
#include "eaae/mapping/explorable.hpp"
#include "eaae/mapping/frontiers.hpp"
#include "eaae/mapping/log_odds_codes.hpp"
#include "eaae/mapping/voxel_pages.hpp"
#include "eaae/mapping/voxel_slots.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae {
namespace {

using Pages = VoxelPages<std::int32_t>;

TEST(VoxelPages, UnwrittenVoxelsReadTheFillAndTakeNoPage) {
  Pages p(1'000'000'000, -1);
  EXPECT_EQ(p.Get(0), -1);
  EXPECT_EQ(p.Get(999'999'999), -1);
  p.Set(12345, -1);  // the fill: nothing to keep
  EXPECT_EQ(p.pages(), 0);
  p.Set(12345, 7);
  EXPECT_EQ(p.pages(), 1);
  EXPECT_EQ(p.Get(12345), 7);
  EXPECT_EQ(p.Get(12344), -1);  // same page, not written
  EXPECT_EQ(p.Get(12345 + Pages::kPageSize), -1);
  p.Ref(999'999'999) = 3;
  EXPECT_EQ(p.pages(), 2);
  // Two pages of 64 voxels, two leaves of 16 page pointers, two chunks of 64 leaf pointers, and
  // the directory's top: a pointer per 65 536 voxels, 15 259 for a billion (122 072 bytes).
  EXPECT_EQ(p.bytes(), 2 * 64 * 4 + 2 * 16 * 8 + 2 * 64 * 8 + 15'259 * 8);
  VoxelPages<float> f(100, std::numeric_limits<float>::quiet_NaN());
  f.Set(5, std::numeric_limits<float>::quiet_NaN());  // a NaN fill is the fill too
  EXPECT_EQ(f.pages(), 0);
}

TEST(VoxelPages, PagesComeInIndexOrderAndCopiesAreIndependent) {
  Pages p(10'000'000, 0);
  const std::vector<std::int64_t> written = {9'999'999, 5, 4'000'000, 70, 262'144 * 3 + 1};
  for (std::int64_t i : written) p.Ref(i) = static_cast<std::int32_t>(i % 1000 + 1);
  std::vector<std::int64_t> seen;
  p.ForEachPage([&](std::int64_t first, const std::int32_t* v, int count) {
    for (int k = 0; k < count; ++k) {
      if (v[k] != 0) seen.push_back(first + k);
    }
  });
  std::vector<std::int64_t> sorted = written;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(seen, sorted);
  Pages copy = p;
  copy.Ref(5) = 99;
  EXPECT_EQ(p.Get(5), 6);
  EXPECT_EQ(copy.Get(5), 99);
  EXPECT_EQ(copy.Get(9'999'999), 1000);
  p.Clear();
  EXPECT_EQ(p.pages(), 0);
  EXPECT_EQ(p.Get(9'999'999), 0);
  EXPECT_EQ(copy.Get(70), 71);
}

TEST(VoxelPages, ThreadsWritingDistinctVoxelsOfTheSamePagesLoseNothing) {
  Pages p(1 << 22, 0);
  constexpr int kThreads = 4;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&p, t] {
      // Interleaved: every page is wanted by every thread at once.
      for (std::int64_t i = t; i < (1 << 22); i += kThreads)
        p.Ref(i) = static_cast<int>(i & 1023) + 1;
    });
  }
  for (auto& th : threads) th.join();
  std::int64_t wrong = 0;
  for (std::int64_t i = 0; i < (1 << 22); ++i) wrong += p.Get(i) != static_cast<int>(i & 1023) + 1;
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(p.pages(), (1 << 22) / Pages::kPageSize);
}

// 60 frames of a loop through pillars.
std::vector<DepthFrame> Flight(const World& w) {
  const DepthCamera cam{CameraParams{}};
  RandomStream rng(5, "sensor");
  std::vector<DepthFrame> frames;
  for (int k = 0; k < 60; ++k) {
    const double a = 2.0 * M_PI * k / 60.0;
    const Vec3 p(3.0 * std::cos(a) - 3.0, 2.0 * std::sin(a), 1.2);
    frames.push_back(cam.Capture(w, p, YawAttitude(a + M_PI / 2), rng));
  }
  return frames;
}

// Random inserts, reassignments, erases and lookups over a narrow key range (so that probe runs
// are long and wrap around the table), checked at every step against std::unordered_map.
TEST(VoxelSlots, HoldsWhatAnUnorderedMapHoldsThroughInsertsAndErases) {
  VoxelSlots slots;
  std::unordered_map<std::int64_t, std::int32_t> reference;
  RandomStream rng(3, "slots");
  std::int64_t mismatches = 0;
  for (int step = 0; step < 200'000; ++step) {
    // Keys in runs of neighbours, as a frontier's voxels are, and a drift so the set moves.
    const std::int64_t key = step / 50 + rng.UniformInt(0, 2000);
    const int op = rng.UniformInt(0, 2);
    if (op == 0) {
      slots.Set(key, step);
      reference[key] = step;
    } else if (op == 1) {
      slots.Erase(key);
      reference.erase(key);
    }
    const auto it = reference.find(key);
    mismatches += slots.Find(key) != (it == reference.end() ? -1 : it->second) ? 1 : 0;
    mismatches += slots.size() != reference.size() ? 1 : 0;
  }
  EXPECT_EQ(mismatches, 0);
  for (const auto& [key, slot] : reference) mismatches += slots.Find(key) != slot ? 1 : 0;
  EXPECT_EQ(mismatches, 0);
}

TEST(VoxelSlots, MemoryFollowsTheVoxelsHeldNow) {
  VoxelSlots slots;
  EXPECT_EQ(slots.Find(5), -1);
  EXPECT_EQ(slots.bytes(), 0);
  for (std::int32_t i = 0; i < 100'000; ++i) slots.Set(7 * std::int64_t{i}, i);
  // At most half full: 262 144 entries of 12 bytes for 100 000 voxels.
  EXPECT_EQ(slots.bytes(), 262'144 * 12);
  for (std::int32_t i = 0; i < 99'990; ++i) slots.Erase(7 * std::int64_t{i});
  EXPECT_EQ(slots.size(), 10u);
  for (std::int32_t i = 99'990; i < 100'000; ++i) EXPECT_EQ(slots.Find(7 * std::int64_t{i}), i);
  // Halved whenever under an eighth full as it emptied: ten voxels in 64 entries.
  EXPECT_EQ(slots.bytes(), 64 * 12);
}

// The codes of OctoMap's default model, as a map derives them.
LogOddsCodes DefaultCodes() {
  const auto l = [](double p) { return static_cast<float>(std::log(p / (1.0 - p))); };
  return LogOddsCodes(l(0.5), l(0.7), l(0.4), l(0.1192), l(0.971));
}

TEST(LogOddsCodes, HitsAndMissesGiveTheFloatsOfTheSumsToTheBit) {
  LogOddsCodes book = DefaultCodes();
  const auto l = [](double p) { return static_cast<float>(std::log(p / (1.0 - p))); };
  const float hit = l(0.7), miss = l(0.4), lo = l(0.1192), hi = l(0.971);
  RandomStream rng(7, "updates");
  std::set<std::uint32_t> seen;
  for (int voxel = 0; voxel < 2000; ++voxel) {
    std::uint16_t code = LogOddsCodes::kUnknown;
    float value = std::numeric_limits<float>::quiet_NaN();
    for (int frame = 0; frame < 60; ++frame) {
      const bool is_hit = rng.UniformInt(0, 2) == 0;
      code = is_hit ? book.AfterHit(code) : book.AfterMiss(code);
      value = std::clamp((value != value ? 0.0f : value) + (is_hit ? hit : miss), lo, hi);
      ASSERT_EQ(std::bit_cast<std::uint32_t>(book.Value(code)), std::bit_cast<std::uint32_t>(value))
          << "voxel " << voxel << " frame " << frame;
      ASSERT_EQ(LogOddsCodes::Occupied(code), value >= 0.0f);
      seen.insert(std::bit_cast<std::uint32_t>(value));
    }
  }
  EXPECT_EQ(book.size(), static_cast<int>(seen.size()));
  EXPECT_EQ(book.rounded(), 0);
  EXPECT_TRUE(std::isnan(book.Value(LogOddsCodes::kUnknown)));
  EXPECT_EQ(book.Code(std::numeric_limits<float>::quiet_NaN()), LogOddsCodes::kUnknown);
}

TEST(LogOddsCodes, BeyondAStatesCodesANewValueIsTheNearestHeld) {
  LogOddsCodes book = DefaultCodes();
  // 32 767 free values, 5e-5 apart from -1.9 up; then one more free value between two of them.
  std::vector<std::uint16_t> codes;
  for (int k = 0; k < 32767; ++k) codes.push_back(book.Code(-1.9f + 5e-5f * static_cast<float>(k)));
  EXPECT_EQ(book.rounded(), 0);
  const std::uint16_t near = book.Code(-1.9f + 5e-5f * 1000.3f);
  EXPECT_EQ(book.rounded(), 1);
  EXPECT_EQ(near, codes[1000]);
  EXPECT_FALSE(LogOddsCodes::Occupied(near));
  // The occupied codes are a state's own: a new occupied value still gets one, to the bit.
  const std::uint16_t occupied = book.Code(1.2345f);
  EXPECT_TRUE(LogOddsCodes::Occupied(occupied));
  EXPECT_EQ(book.Value(occupied), 1.2345f);
  EXPECT_EQ(book.rounded(), 1);
}

TEST(LogOddsCodes, ACopyLearnsApartFromItsOriginal) {
  LogOddsCodes book = DefaultCodes();
  const std::uint16_t a = book.AfterHit(LogOddsCodes::kUnknown);
  LogOddsCodes copy(book);
  EXPECT_EQ(copy.Value(a), book.Value(a));
  const std::uint16_t b = copy.AfterHit(a);
  EXPECT_EQ(copy.size(), 2);
  EXPECT_EQ(book.size(), 1);
  EXPECT_EQ(book.AfterHit(a), b);  // the same value learnt apart takes the same next code
}

TEST(SparseMap, ASiteSizedMapHoldsWhatItSawInLittleMemoryAndAgreesWithASmallOne) {
  const World w(io::LoadWorldSpec("pillars"));
  MapParams params;
  // 200 x 200 x 20 m: 8e8 voxels, 4 GB as dense log-odds and states.
  const Aabb site{Vec3(-100, -100, 0), Vec3(100, 100, 20)};
  auto big = MakeOccupancyMap(params, site);
  auto small = MakeOccupancyMap(params, w.bounds());
  ASSERT_EQ(big->geometry().size(), 800'000'000);
  for (const DepthFrame& f : Flight(w)) {
    big->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
    small->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
  }
  std::int64_t known = 0, differ = 0;
  small->ForEachKnown([&](std::int64_t i, float l) {
    ++known;
    const auto j = big->geometry().IndexOf(small->geometry().Center(i));
    ASSERT_TRUE(j.has_value());
    differ += big->LogOdds(*j) != l ? 1 : 0;
  });
  EXPECT_GT(known, 100'000);
  EXPECT_EQ(differ, 0);
  // The walls past the pillars' bounds are in the site's.
  const MapCounts c = big->Counts();
  EXPECT_GE(c.free + c.occupied, known);
  // A float a voxel in pages of 64 along x (rows partly seen cost whole pages) and the frame's
  // stamps, about 3 MB: 17.2 bytes per known voxel here. Dense, the log-odds alone would be
  // 3.2e9 bytes, 14 000 per known voxel.
  const double per_known =
      static_cast<double>(big->MemoryBytes()) / static_cast<double>(c.free + c.occupied);
  EXPECT_LT(per_known, 24.0) << big->MemoryBytes() << " bytes for " << known << " known voxels";
}

TEST(SparseMap, TheBtFileIsTheOneLiboctomapWritesFromTheWholeTree) {
  const World w(io::LoadWorldSpec("pillars"));
  auto map = MakeOccupancyMap(MapParams{}, w.bounds());
  for (const DepthFrame& f : Flight(w))
    map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, nullptr);
  const std::string path = ::testing::TempDir() + "/pruned.bt";
  io::WriteBt(*map, path);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ours;
  ours << in.rdbuf();
  auto tree = io::ToOcTree(*map);
  std::stringstream theirs;
  ASSERT_TRUE(tree->writeBinary(theirs));
  EXPECT_GT(ours.str().size(), 10'000u);
  EXPECT_TRUE(ours.str() == theirs.str());
}

TEST(SparseMap, AnUnknownRegionLargerThanTheMarkListsIsCountedWhole) {
  // 10 x 10 x 5 m, free but for an unknown box of 8 x 8 x 4.5 m: 288 000 voxels, past the
  // lists of marked voxels (2^18), so the search clears its marks page by page.
  MapParams params;
  auto map = MakeOccupancyMap(params, Aabb{Vec3(0, 0, 0), Vec3(10, 10, 5)});
  const GridGeometry& g = map->geometry();
  std::int64_t unknown = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Index3 c = g.Coord(i);
    const bool inside =
        c.x() >= 10 && c.x() < 90 && c.y() >= 10 && c.y() < 90 && c.z() >= 3 && c.z() < 48;
    unknown += inside ? 1 : 0;
    map->SetLogOdds(i, inside ? std::numeric_limits<float>::quiet_NaN() : -1.0f);
  }
  ASSERT_EQ(unknown, 288'000);
  FrontierSet f(g);
  f.Recompute(*map);
  Esdf esdf(g, EsdfParams{});
  esdf.Recompute(*map);
  const ExplorableSpace space(*map, esdf, ExplorableParams{0.25, 0.25});
  // Every unknown voxel is a place (nothing occupied, 1 m from the bounds), so all are covered.
  EXPECT_NEAR(space.UnexploredVolumeM3(f.voxels()), 288.0, 1e-6);
  EXPECT_NEAR(space.UnexploredVolumeM3(f.voxels()), 288.0, 1e-6);  // the marks were cleared
  EXPECT_TRUE(space.AnyExplorable(f.voxels()));
}

}  // namespace
}  // namespace eaae
