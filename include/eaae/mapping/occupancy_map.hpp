#pragma once
// Probabilistic occupancy map with OctoMap semantics (Hornung et al. 2013): log-odds per voxel,
// max-range insertion, each voxel updated once per frame with occupied taking precedence,
// clamping. Two backends answer alike: a dense native grid built for speed and liboctomap's OcTree.
#include <algorithm>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/mapping/grid.hpp"
#include "eaae/mapping/voxel_pages.hpp"

namespace eaae {

class ThreadPool;

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// OctoMap's default sensor model.
struct SensorModel {
  double prob_hit{0.7};
  double prob_miss{0.4};
  double clamp_min{0.1192};
  double clamp_max{0.971};
  double occupancy_threshold{0.5};
  void Validate() const;
};

enum class MapBackend { kNative, kOctomap };

struct MapParams {
  double resolution_m{0.1};
  MapBackend backend{MapBackend::kNative};
  double max_voxels{2e9};
  SensorModel sensor_model;
  /// Threads that walk a frame's rays (native backend). The update is the same for any count:
  /// each thread keeps the voxels its rays cross in first-visit order, merged in ray order.
  int threads{2};
  static constexpr Choice<MapBackend> kBackends[] = {{MapBackend::kNative, "native"},
                                                     {MapBackend::kOctomap, "octomap"}};
  /// The `map` section's fields (eaae/core/params.hpp).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"resolution_m", &resolution_m, Closed(0.01, 10), "voxel edge, m"});
    a->Visit(ChoiceParam<MapBackend>{"backend", &backend, kBackends,
                                     "native (dense arrays) or octomap (liboctomap's OcTree)"});
    a->Visit(Param{"max_voxels", &max_voxels, Ge(1), "largest grid accepted inside the bounds"});
    a->Visit(Param{"threads", &threads, Closed(1, 64), "threads that walk a frame's rays"});
  }
  void Validate() const;
};

/// What one frame changed, for incremental consumers (frontiers, ESDF).
struct ScanUpdate {
  std::vector<std::int64_t> changed;   ///< voxels whose state (unknown/free/occupied) changed
  Index3 touched_min{Index3::Zero()};  ///< grid-coordinate box of every voxel updated
  Index3 touched_max{Index3::Constant(-1)};
  std::int64_t updated_voxels{0};
  std::int64_t newly_known{0};  ///< voxels that were unknown before this frame
  bool Touched() const { return (touched_max.array() >= touched_min.array()).all(); }
};

/// A frame's voxel updates, in a form another map of the same grid applies without walking the
/// rays: the voxels the frame hit and those its rays crossed (each once; a voxel hit is not in
/// `miss`). What a team's UAV sends its teammates.
struct VoxelUpdate {
  std::vector<std::int64_t> hit, miss;
  bool empty() const { return hit.empty() && miss.empty(); }
};

struct MapCounts {
  std::int64_t free{0};
  std::int64_t occupied{0};
  std::int64_t unknown{0};
  std::int64_t total() const { return free + occupied + unknown; }
  double known_fraction() const {
    return total() > 0 ? static_cast<double>(free + occupied) / static_cast<double>(total()) : 0.0;
  }
};

class OccupancyMap {
 public:
  OccupancyMap(const GridGeometry& geometry, const SensorModel& model);
  virtual ~OccupancyMap();

  virtual std::string backend_name() const = 0;
  /// An independent copy of the map (the same backend; a ray-walking pool is shared).
  virtual std::unique_ptr<OccupancyMap> Clone() const = 0;
  const GridGeometry& geometry() const { return geometry_; }
  const SensorModel& model() const { return model_; }

  /// Log-odds of a voxel, NaN when unknown.
  virtual float LogOdds(std::int64_t index) const = 0;
  VoxelState State(std::int64_t index) const {
    if (log_odds_codes_ != nullptr) return StateOfCode(log_odds_codes_->Get(index));
    return StateOf(LogOdds(index));
  }
  /// States of voxels first..first + count - 1 (VoxelState values) into out.
  void ReadStates(std::int64_t first, std::int64_t count, std::uint8_t* out) const {
    if (log_odds_codes_ == nullptr) {
      for (std::int64_t k = 0; k < count; ++k) out[k] = static_cast<std::uint8_t>(State(first + k));
      return;
    }
    constexpr std::int64_t kPage = VoxelPages<std::uint16_t>::kPageSize;
    while (count > 0) {
      const std::int64_t offset = first & (kPage - 1), run = std::min(count, kPage - offset);
      const std::uint16_t* p = log_odds_codes_->FindPage(first);
      if (p == nullptr) {
        std::fill(out, out + run, static_cast<std::uint8_t>(VoxelState::kUnknown));
      } else {
        // Branch-free, so that the loop vectorises: unknown 0, free 1, occupied 2.
        for (std::int64_t k = 0; k < run; ++k) {
          const std::uint16_t c = p[offset + k];
          out[k] = static_cast<std::uint8_t>((c != 0 ? 1 : 0) + (c >> 15));
        }
      }
      first += run, count -= run, out += run;
    }
  }
  /// Reads the states of voxels near one another, as State does, looking a page of voxels up
  /// once for consecutive reads in it (probes around a point: a row's voxels share pages).
  /// Valid while the map is unchanged; one per thread.
  class StateCursor {
   public:
    explicit StateCursor(const OccupancyMap& map) : map_(map) {}
    VoxelState operator()(std::int64_t index) {
      const VoxelPages<std::uint16_t>* codes = map_.log_odds_codes_;
      if (codes == nullptr) return map_.State(index);
      constexpr std::int64_t kPage = VoxelPages<std::uint16_t>::kPageSize;
      const std::int64_t page = index >> VoxelPages<std::uint16_t>::kPageBits;
      if (page != page_) {
        page_ = page;
        data_ = codes->FindPage(index);
      }
      return StateOfCode(data_ == nullptr ? codes->fill() : data_[index & (kPage - 1)]);
    }

   private:
    const OccupancyMap& map_;
    std::int64_t page_{-1};
    const std::uint16_t* data_{nullptr};
  };
  /// The state of a voxel's code in log_odds_codes_: 0 unknown, top bit set occupied.
  static VoxelState StateOfCode(std::uint16_t code) {
    return static_cast<VoxelState>((code != 0 ? 1 : 0) + (code >> 15));
  }
  /// The state a log-odds value stands for.
  VoxelState StateOf(float log_odds) const {
    if (log_odds != log_odds) return VoxelState::kUnknown;
    return log_odds >= occupied_log_ ? VoxelState::kOccupied : VoxelState::kFree;
  }
  /// State of the voxel holding p; a point outside the grid is unknown.
  VoxelState StateAt(const Vec3& p_W) const {
    const auto i = geometry_.IndexOf(p_W);
    return i ? State(*i) : VoxelState::kUnknown;
  }
  /// Integrates one frame: rays from origin to each hit (the hit voxel occupied, the rest free)
  /// and to each free end (all free). Only voxels inside the grid are touched. Endpoints are
  /// discretised first, as OctoMap's insertPointCloud(..., discretize = true) does: one ray per
  /// end voxel, to its centre, a voxel with any hit counting as hit.
  virtual void Integrate(const Vec3& origin_W, std::span<const Vec3> hits_W,
                         std::span<const Vec3> free_ends_W, ScanUpdate* update) = 0;
  /// The voxel updates of the last Integrate (empty before the first).
  virtual void LastFrameUpdate(VoxelUpdate* out) const = 0;
  /// Applies another map's frame (its LastFrameUpdate): one hit on each voxel of `hit` and one
  /// miss on each of `miss`, clamped, as Integrate updates the voxels its rays reach. Indices
  /// outside the grid are skipped.
  virtual void Apply(const VoxelUpdate& voxels, ScanUpdate* update);
  /// Calls f(index, log_odds) for every known voxel, in no particular order.
  virtual void ForEachKnown(const std::function<void(std::int64_t, float)>& f) const = 0;
  /// Sets a voxel's log-odds directly (NaN makes it unknown): for tests and map loading.
  virtual void SetLogOdds(std::int64_t index, float log_odds) = 0;
  /// Bytes the map's voxels take (and a native map's per-frame stamps), for memory budgets.
  virtual std::int64_t MemoryBytes() const = 0;

  /// Marks the unknown voxels within radius of a point free (one miss update): the space the
  /// vehicle itself occupies at start-up, which its camera cannot see (blind below 0.5 m).
  void MarkFree(const Vec3& center_W, double radius_m, ScanUpdate* update);
  /// Log-odds MarkFree gives: free, but above one ray's miss, so that space assumed free is
  /// told from space a ray has crossed (RayConfirmedFree).
  float assumed_free_log() const { return 0.5f * miss_log_; }
  /// Free, and at least as sure as one ray's miss: crossed by rays, not assumed, and not a voxel
  /// hit and missed in turn (a surface that grazing rays carve).
  bool RayConfirmedFree(std::int64_t index) const {
    return State(index) == VoxelState::kFree && LogOdds(index) <= miss_log_;
  }
  /// Makes the occupied voxels within radius of a point free (as after one miss): the
  /// space the vehicle's body fills now, which false returns (sensor faults) may have marked.
  void ClearOccupied(const Vec3& center_W, double radius_m, ScanUpdate* update);

  MapCounts Counts() const;
  float hit_log() const { return hit_log_; }
  float miss_log() const { return miss_log_; }
  float clamp_min_log() const { return clamp_min_log_; }
  float clamp_max_log() const { return clamp_max_log_; }

 protected:
  /// For Clone: the scratch is fresh, and a backend with log-odds codes points
  /// log_odds_codes_ at its copy.
  OccupancyMap(const OccupancyMap& other);
  OccupancyMap& operator=(const OccupancyMap&) = delete;
  GridGeometry geometry_;
  SensorModel model_;
  /// Sets every voxel in state `from` within radius of center to one miss (free).
  void SetInBall(const Vec3& center_W, double radius_m, VoxelState from, float log_odds,
                 ScanUpdate* update);
  /// Fills hit_centers_ and free_centers_ with one voxel centre per distinct end voxel, in the
  /// order of first occurrence (hits first). `pool`: threads that compute the keys (the merge
  /// that keeps first occurrences is one pass in order).
  void Discretize(std::span<const Vec3> hits_W, std::span<const Vec3> free_ends_W,
                  class ThreadPool* pool = nullptr);

  float hit_log_, miss_log_, clamp_min_log_, clamp_max_log_, occupied_log_;
  std::vector<Vec3> hit_centers_, free_centers_;
  /// A backend that keeps every voxel's log-odds as a code in pages (0 unknown, the top bit set
  /// for occupied: StateOfCode) points here to them, so that State, the hottest query of
  /// frontiers, the ESDF and collision checks, skips the virtual call.
  const VoxelPages<std::uint16_t>* log_odds_codes_{nullptr};

 private:
  std::unique_ptr<class KeySet64> end_keys_;
  std::unique_ptr<class BoxStamps> end_stamp_;  // over the box of a frame's end voxels
  std::uint8_t end_frame_{0};
  // Per end point: its voxel key, and whether the voxel is in the grid.
  struct EndKey {
    Index3 key;
    bool in_grid;
  };
  std::vector<EndKey> end_codes_;
  std::vector<Index3> share_box_;  // per share of Discretize's pass: its box's min and max
};

/// `pool`: threads for the native backend's ray walks, shared with other parts of a pipeline
/// (its own of params.threads when null).
std::unique_ptr<OccupancyMap> MakeOccupancyMap(const MapParams& params, const Aabb& bounds,
                                               std::shared_ptr<ThreadPool> pool = nullptr);

/// Traverses the voxels from origin to end as OctoMap's computeRayKeys does (Amanatides-Woo):
/// the origin's voxel included, the end's voxel excluded. Calls f(key) with global keys.
template <typename F>
void TraverseRay(const Vec3& origin_W, const Vec3& end_W, double resolution_m, F&& f);

double ProbabilityToLogOdds(double probability);
/// Binary entropy in bits of the occupancy probability of a log-odds value (NaN: 1 bit).
double EntropyBits(float log_odds);
/// SPEC map metrics over all voxels inside the bounds.
double ExploredFraction(const OccupancyMap& map);
double EntropyBitsPerCell(const OccupancyMap& map);

}  // namespace eaae

#include "eaae/mapping/traverse_ray_impl.hpp"
