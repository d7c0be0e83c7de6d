// Map integration, frontier and ESDF updates per 160 x 120 frame, native against liboctomap,
// on the same frames: a flight through `pillars`.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <unordered_map>

#include "eaae/core/random.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/mapping/esdf.hpp"
#include "eaae/mapping/frontiers.hpp"
#include "eaae/mapping/voxel_slots.hpp"
#include "eaae/sensing/depth_camera.hpp"

namespace eaae {
namespace {

struct Flight {
  std::unique_ptr<World> world;
  std::vector<DepthFrame> frames;
};

// The loop's position at angle a (rad).
Vec3 FlightPosition(double a) {
  return Vec3(4.0 * std::cos(a) - 4.0, 4.0 * std::sin(a) * 0.5, 1.0 + 0.3 * std::sin(3 * a));
}

// 100 frames along a loop around the start, turning as it goes.
const Flight& PillarsFlight() {
  static const Flight flight = [] {
    Flight f;
    f.world = std::make_unique<World>(io::LoadWorldSpec("pillars"));
    const DepthCamera camera{CameraParams{}};
    RandomStream rng(1, "sensor");
    for (int k = 0; k < 100; ++k) {
      const double a = 2.0 * M_PI * k / 100.0;
      f.frames.push_back(
          camera.Capture(*f.world, FlightPosition(a), YawAttitude(a + M_PI / 2), rng));
    }
    return f;
  }();
  return flight;
}

void IntegrateFrames(benchmark::State& state, MapBackend backend, int threads = 1) {
  const Flight& f = PillarsFlight();
  MapParams params;
  params.backend = backend;
  params.threads = threads;
  auto map = MakeOccupancyMap(params, f.world->bounds());
  size_t k = 0;
  ScanUpdate update;
  for (auto _ : state) {
    const DepthFrame& frame = f.frames[k++ % f.frames.size()];
    update.changed.clear();
    map->Integrate(frame.origin_W, frame.hits_W, frame.free_ends_W, &update);
    benchmark::DoNotOptimize(update.updated_voxels);
  }
  state.counters["rays"] = benchmark::Counter(
      static_cast<double>(f.frames[0].hits_W.size() + f.frames[0].free_ends_W.size()));
}

// Argument: threads walking the rays.
void BM_IntegrateFrame_Native(benchmark::State& state) {
  IntegrateFrames(state, MapBackend::kNative, static_cast<int>(state.range(0)));
}
void BM_IntegrateFrame_Octomap(benchmark::State& state) {
  IntegrateFrames(state, MapBackend::kOctomap);
}
BENCHMARK(BM_IntegrateFrame_Native)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IntegrateFrame_Octomap)->Unit(benchmark::kMillisecond);

// Frontier and ESDF updates after each frame, on the native map.
void BM_FrontierAndEsdfUpdate(benchmark::State& state) {
  const Flight& f = PillarsFlight();
  auto map = MakeOccupancyMap(MapParams{}, f.world->bounds());
  FrontierSet frontiers(map->geometry());
  Esdf esdf(map->geometry(), EsdfParams{});
  std::vector<ScanUpdate> updates(f.frames.size());
  double frontier_ms = 0.0, esdf_ms = 0.0;
  size_t k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const DepthFrame& frame = f.frames[k % f.frames.size()];
    ScanUpdate u;
    map->Integrate(frame.origin_W, frame.hits_W, frame.free_ends_W, &u);
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    frontiers.Update(*map, u.changed);
    const auto t1 = std::chrono::steady_clock::now();
    esdf.Update(*map, u);
    const auto t2 = std::chrono::steady_clock::now();
    frontier_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    esdf_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
    ++k;
  }
  state.counters["frontier_ms"] = benchmark::Counter(frontier_ms / static_cast<double>(k));
  state.counters["esdf_ms"] = benchmark::Counter(esdf_ms / static_cast<double>(k));
}
BENCHMARK(BM_FrontierAndEsdfUpdate)->Unit(benchmark::kMillisecond);

// The whole field over the pillars map after the flight's frames: the transforms' cost per voxel,
// apart from which voxels a frame dirties.
void BM_EsdfRecompute(benchmark::State& state) {
  const Flight& f = PillarsFlight();
  auto map = MakeOccupancyMap(MapParams{}, f.world->bounds());
  for (const DepthFrame& frame : f.frames) {
    map->Integrate(frame.origin_W, frame.hits_W, frame.free_ends_W, nullptr);
  }
  Esdf esdf(map->geometry(), EsdfParams{});
  for (auto _ : state) {
    esdf.Recompute(*map);
    benchmark::ClobberMemory();
  }
  state.counters["voxels"] = benchmark::Counter(static_cast<double>(map->geometry().size()));
}
BENCHMARK(BM_EsdfRecompute)->Unit(benchmark::kMillisecond);

// The frontier's slot lookups in the pattern of a frontier update: 10 000 voxels changed a
// "frame" on a front that moves through a 2000 x 2000 x 200 grid, each asked with its six
// neighbours, a third of them added and a third dropped. VoxelSlots against std::unordered_map.
template <typename Slots>
void FrontierSlotOps(benchmark::State& state) {
  constexpr std::int64_t kNx = 2000, kNy = 2000;
  const std::int64_t strides[7] = {0, 1, -1, kNx, -kNx, kNx * kNy, -kNx * kNy};
  Slots slots;
  RandomStream rng(4, "slots");
  std::int64_t frame = 0, found = 0;
  for (auto _ : state) {
    const std::int64_t front = 1000 + 5 * (frame++ % 300);  // x of the front, 0.5 m a frame
    for (int k = 0; k < 10'000; ++k) {
      const std::int64_t x = front + rng.UniformInt(-20, 20), y = rng.UniformInt(10, 1989),
                         z = rng.UniformInt(10, 189);
      const std::int64_t i = x + kNx * (y + kNy * z);
      for (std::int64_t d : strides) {
        if constexpr (std::is_same_v<Slots, VoxelSlots>) {
          found += slots.Find(i + d) >= 0 ? 1 : 0;
        } else {
          found += slots.count(i + d);
        }
      }
      const int op = rng.UniformInt(0, 2);
      if constexpr (std::is_same_v<Slots, VoxelSlots>) {
        if (op == 0) slots.Set(i, k);
        if (op == 1) slots.Erase(i);
      } else {
        if (op == 0) slots[i] = k;
        if (op == 1) slots.erase(i);
      }
    }
  }
  benchmark::DoNotOptimize(found);
  state.counters["held"] = benchmark::Counter(static_cast<double>(slots.size()));
}
void BM_FrontierSlots_VoxelSlots(benchmark::State& state) { FrontierSlotOps<VoxelSlots>(state); }
void BM_FrontierSlots_UnorderedMap(benchmark::State& state) {
  FrontierSlotOps<std::unordered_map<std::int64_t, std::int32_t>>(state);
}
// The same number of frames for both, so that both hold the same voxels.
BENCHMARK(BM_FrontierSlots_VoxelSlots)->Iterations(300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrontierSlots_UnorderedMap)->Iterations(300)->Unit(benchmark::kMillisecond);

// One frame at each pose of the flight in turn (a fixed pose would time one view only).
void BM_DepthFrameCapture(benchmark::State& state) {
  const Flight& f = PillarsFlight();
  const DepthCamera camera{CameraParams{}};
  RandomStream rng(2, "sensor");
  size_t k = 0;
  for (auto _ : state) {
    const double a = 2.0 * M_PI * static_cast<double>(k++ % 100) / 100.0;
    DepthFrame frame = camera.Capture(*f.world, FlightPosition(a), YawAttitude(a + M_PI / 2), rng);
    benchmark::DoNotOptimize(frame.hits_W.data());
  }
}
BENCHMARK(BM_DepthFrameCapture)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace eaae
