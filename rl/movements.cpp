// Movements from the network's junction links.
#include "rl/movements.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

namespace fastsim::rl {

std::vector<Movement> junction_movements(const Network& net) {
  std::vector<Movement> out;
  for (size_t j = 0; j < net.junctions.size(); ++j) {
    std::map<std::pair<int, int>, std::vector<int>> links;  // (from edge, to edge) -> links, ordered
    std::set<int> incoming;
    for (int l : net.junctions[j].request_links) {
      if (l < 0) continue;
      const Link& link = net.links[l];
      const int from = net.lanes[link.from_lane].edge;
      if (net.edges[from].internal || link.to_edge < 0) continue;
      incoming.insert(from);
      links[{from, link.to_edge}].push_back(l);
    }
    if (incoming.size() < 2) continue;
    for (auto& [key, ls] : links) {
      std::sort(ls.begin(), ls.end());
      Movement m;
      m.junction = static_cast<int>(j);
      m.from_edge = key.first;
      m.to_edge = key.second;
      m.links = ls;
      const Link& first = net.links[ls.front()];
      m.stop_line = net.position_at(first.from_lane, net.lanes[first.from_lane].length_m, &m.heading_rad);
      m.turn = first.dir == TurnDir::Left ? 1 : first.dir == TurnDir::Right ? -1 : 0;
      out.push_back(std::move(m));
    }
  }
  return out;
}

}  // namespace fastsim::rl
