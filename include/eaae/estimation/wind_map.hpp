#pragma once
// Where the wind differs by place (a doorway, the lee of a building), one estimate for the
// whole world prices every leg in the wind where the UAV happens to be. The wind map keeps the
// wind filter's estimate per coarse horizontal cell where the UAV has flown; a cell's estimate
// decays with age towards the present one (a wind seen long ago says less), and the predictions
// fly in the map: each visited cell is a zone of its own wind (eaae/core/types.hpp WindZone),
// the present estimate elsewhere. UAV-side: it reads the filter's estimates only.
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/core/types.hpp"

namespace eaae {

struct WindMapParams {
  double cell_m{0.0};       ///< horizontal cell side, m; 0: one estimate for the world
  double age_tau_s{120.0};  ///< a cell's difference from the present estimate decays over this
  double fill_tau_s{3.0};   ///< a cell follows the filter over this while the UAV is inside
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"cell_m", &cell_m, Closed(0, 100),
                   "cell of the map of local wind estimates, m (0: one estimate for the world)"});
    a->Visit(Param{"age_tau_s", &age_tau_s, OpenClosed(0, 1e5),
                   "a cell's estimate decays towards the present one over this, s"});
    a->Visit(Param{"fill_tau_s", &fill_tau_s, OpenClosed(0, 1e3),
                   "a cell follows the filter's estimate over this while the UAV is in it, s"});
  }
  void Validate() const { ValidateFields(*this, "estimation.wind_map"); }
};

/// Copyable.
class WindMap {
 public:
  /// Cells of params.cell_m (> 0) over the bounds' horizontal extent; each zone spans the
  /// bounds' height. Throws ParameterError for parameters out of range.
  WindMap(const Aabb& bounds, const WindMapParams& params);
  /// The filter's estimate `wind_W` with the UAV at p_W at t_s, dt_s after the last update.
  void Update(const Vec3& p_W, const Vec3& wind_W, double t_s, double dt_s);
  /// The local estimate at p_W at t_s, with `present_W` the filter's estimate now.
  Vec3 At(const Vec3& p_W, const Vec3& present_W, double t_s) const;
  /// Every visited cell as a zone of its estimate at t_s.
  std::vector<WindZone> Zones(const Vec3& present_W, double t_s) const;
  int visited() const { return visited_; }

 private:
  struct Cell {
    Vec3 wind_W{Vec3::Zero()};
    double t_s{0.0};
    bool seen{false};
  };
  int CellOf(const Vec3& p_W) const;  // -1 outside
  Vec3 Aged(const Cell& c, const Vec3& present_W, double t_s) const;

  WindMapParams params_;
  Aabb bounds_;
  int nx_{0}, ny_{0};
  std::vector<Cell> cells_;
  int visited_{0};
};

}  // namespace eaae
