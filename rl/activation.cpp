// Activation-zone lookup table.
#include "rl/activation.hpp"

#include <algorithm>

namespace fastsim::rl {

ActivationMap build_activation_map(const Network& net, const RlScenario& sc) {
  ActivationMap m;
  m.from_m.assign(net.lanes.size(), 1.0);
  m.to_m.assign(net.lanes.size(), 0.0);
  constexpr double kEnd_m = 0.5;  // a zone reaching within half a metre of a lane end covers it
  for (const ActivationZone& z : sc.activation_zones)
    for (int l : net.edges[z.edge].lanes) {
      m.from_m[l] = std::min(m.from_m[l] > m.to_m[l] ? z.from_m : m.from_m[l], z.from_m);
      m.to_m[l] = std::max(m.to_m[l], z.to_m);
    }
  for (size_t l = 0; l < net.lanes.size(); ++l) {
    const Lane& lane = net.lanes[l];
    if (!lane.internal || lane.entered_by_link < 0) continue;
    const Link& in = net.links[lane.entered_by_link];
    const int before = in.from_lane;
    bool covered = m.from_m[before] <= m.to_m[before] && m.to_m[before] >= net.lanes[before].length_m - kEnd_m;
    for (int out : lane.links) {
      const int after = net.links[out].next_lane;
      covered = covered || (m.from_m[after] <= m.to_m[after] && m.from_m[after] <= kEnd_m);
    }
    if (covered) {
      m.from_m[l] = 0.0;
      m.to_m[l] = lane.length_m;
    }
  }
  return m;
}

}  // namespace fastsim::rl
