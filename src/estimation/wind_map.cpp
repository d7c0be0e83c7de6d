#include "eaae/estimation/wind_map.hpp"

#include <algorithm>
#include <cmath>

#include "eaae/core/error.hpp"

namespace eaae {

WindMap::WindMap(const Aabb& bounds, const WindMapParams& params)
    : params_(params), bounds_(bounds) {
  params_.Validate();
  Require(params.cell_m > 0.0, "estimation.wind_map.cell_m", params.cell_m, "> 0 for a map");
  const Vec3 size = bounds.max_W - bounds.min_W;
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / params.cell_m)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / params.cell_m)));
  cells_.assign(static_cast<size_t>(nx_) * static_cast<size_t>(ny_), Cell{});
}

int WindMap::CellOf(const Vec3& p_W) const {
  const Vec3 d = (p_W - bounds_.min_W) / params_.cell_m;
  if (!(d.x() >= 0.0 && d.y() >= 0.0)) return -1;
  const int i = static_cast<int>(std::floor(d.x())), j = static_cast<int>(std::floor(d.y()));
  if (i >= nx_ || j >= ny_) return -1;
  return j * nx_ + i;
}

void WindMap::Update(const Vec3& p_W, const Vec3& wind_W, double t_s, double dt_s) {
  const int k = CellOf(p_W);
  if (k < 0) return;
  Cell& c = cells_[static_cast<size_t>(k)];
  if (!c.seen) {
    c.wind_W = wind_W;
    c.seen = true;
    ++visited_;
  } else {
    c.wind_W += std::min(1.0, std::max(0.0, dt_s) / params_.fill_tau_s) * (wind_W - c.wind_W);
  }
  c.t_s = t_s;
}

Vec3 WindMap::Aged(const Cell& c, const Vec3& present_W, double t_s) const {
  const double keep = std::exp(-std::max(0.0, t_s - c.t_s) / params_.age_tau_s);
  return present_W + keep * (c.wind_W - present_W);
}

Vec3 WindMap::At(const Vec3& p_W, const Vec3& present_W, double t_s) const {
  const int k = CellOf(p_W);
  if (k < 0 || !cells_[static_cast<size_t>(k)].seen) return present_W;
  return Aged(cells_[static_cast<size_t>(k)], present_W, t_s);
}

std::vector<WindZone> WindMap::Zones(const Vec3& present_W, double t_s) const {
  std::vector<WindZone> zones;
  zones.reserve(static_cast<size_t>(visited_));
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Cell& c = cells_[static_cast<size_t>(j * nx_ + i)];
      if (!c.seen) continue;
      WindZone z;
      z.box.min_W = Vec3(bounds_.min_W.x() + i * params_.cell_m,
                         bounds_.min_W.y() + j * params_.cell_m, bounds_.min_W.z());
      z.box.max_W = Vec3(z.box.min_W.x() + params_.cell_m, z.box.min_W.y() + params_.cell_m,
                         bounds_.max_W.z());
      z.wind_W_mps = Aged(c, present_W, t_s);
      zones.push_back(z);
    }
  }
  return zones;
}

}  // namespace eaae
