// Lookups and geometry of the immutable network (sim/net/network.hpp).
#include <algorithm>
#include <cmath>

#include "sim/net/network.hpp"

namespace fastsim {

int Network::traffic_light_index(const std::string& id) const {
  for (size_t i = 0; i < traffic_lights.size(); ++i)
    if (traffic_lights[i].id == id) return static_cast<int>(i);
  return -1;
}

int Network::edge_index(const std::string& id) const {
  const auto it = edge_by_id.find(id);
  return it == edge_by_id.end() ? -1 : it->second;
}

Point Network::position_at(int lane_idx, double pos_m, double* heading_rad) const {
  const Lane& lane = lanes[lane_idx];
  // SUMO lane lengths may differ from the geometric shape length; positions scale onto the shape.
  const double geo_len = lane.shape_offset_m.back();
  const double s = std::clamp(pos_m * (geo_len > 0 ? geo_len / lane.length_m : 0.0), 0.0, geo_len);
  size_t i = 1;
  while (i + 1 < lane.shape.size() && lane.shape_offset_m[i] < s) ++i;
  const Point a = lane.shape[i - 1], b = lane.shape[i];
  const double seg = lane.shape_offset_m[i] - lane.shape_offset_m[i - 1];
  const double f = seg > 0 ? (s - lane.shape_offset_m[i - 1]) / seg : 0.0;
  if (heading_rad) *heading_rad = std::atan2(b.y - a.y, b.x - a.x);
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
}

}  // namespace fastsim
