// Builds the route table by walking each route's lanes backwards from its exit edge.
#include "sim/net/route_table.hpp"

#include <cmath>
#include <cstdlib>

namespace fastsim {

int RouteTable::best_lane(const Network& net, int route, int edge, int from_lane) const {
  double best = -1.0;
  for (int l : net.edges[edge].lanes) best = std::fmax(best, continuation(route, l));
  int chosen = -1;
  for (int l : net.edges[edge].lanes)
    if (continuation(route, l) >= best - kSameContinuation_m &&
        (chosen < 0 || std::abs(net.lanes[l].index - net.lanes[from_lane].index) <
                           std::abs(net.lanes[chosen].index - net.lanes[from_lane].index)))
      chosen = l;
  return chosen;
}

RouteTable build_route_table(const Network& net, const Scenario& sc) {
  RouteTable t;
  t.num_lanes = static_cast<int>(net.lanes.size());
  t.steps.assign(sc.routes.size() * net.lanes.size(), RouteStep{});
  t.continuation_m.assign(sc.routes.size() * net.lanes.size(), -1.0);
  for (size_t r = 0; r < sc.routes.size(); ++r) {
    const std::vector<int>& edges = sc.routes[r].edges;
    auto idx = [&](int lane) { return r * net.lanes.size() + lane; };
    // Backwards so that every continuation is known when its predecessor is computed.
    for (int k = static_cast<int>(edges.size()) - 1; k >= 0; --k) {
      for (int lane : net.edges[edges[k]].lanes) {
        RouteStep& s = t.steps[idx(lane)];
        if (k + 1 == static_cast<int>(edges.size())) {
          s.next_lane = kRouteExit;
          t.continuation_m[idx(lane)] = net.lanes[lane].length_m + kExitContinuation_m;
          continue;
        }
        const int link = net.link_towards(lane, edges[k + 1]);
        if (link < 0) {
          s.next_lane = kRouteDeadEnd;
          t.continuation_m[idx(lane)] = net.lanes[lane].length_m;
          continue;
        }
        s.next_lane = net.links[link].next_lane;
        s.link = link;
        // Through the chain of internal lanes up to the next normal lane.
        double cont = net.lanes[lane].length_m;
        int cur = s.next_lane;
        while (net.lanes[cur].internal) {
          RouteStep& is = t.steps[idx(cur)];
          const int il = net.link_towards(cur, edges[k + 1]);
          cont += net.lanes[cur].length_m;
          if (il < 0) {  // malformed chain: treat as a dead end inside the junction
            is.next_lane = kRouteDeadEnd;
            break;
          }
          is.next_lane = net.links[il].next_lane;
          is.link = il;
          cur = is.next_lane;
        }
        if (!net.lanes[cur].internal) cont += t.continuation_m[idx(cur)];
        t.continuation_m[idx(lane)] = cont;
      }
    }
    // Internal lanes' continuations follow from their successors.
    for (int k = static_cast<int>(edges.size()) - 2; k >= 0; --k)
      for (int lane : net.edges[edges[k]].lanes) {
        int cur = t.steps[idx(lane)].next_lane;
        std::vector<int> chain;
        while (cur >= 0 && net.lanes[cur].internal) {
          chain.push_back(cur);
          cur = t.steps[idx(cur)].next_lane;
        }
        double tail = cur >= 0 ? t.continuation_m[idx(cur)] : 0.0;
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
          tail += net.lanes[*it].length_m;
          t.continuation_m[idx(*it)] = tail;
        }
      }
  }
  t.best_lane_of.assign(t.steps.size(), -1);
  for (size_t r = 0; r < sc.routes.size(); ++r)
    for (size_t l = 0; l < net.lanes.size(); ++l)
      if (!net.lanes[l].internal && t.continuation_m[r * net.lanes.size() + l] >= 0.0)
        t.best_lane_of[r * net.lanes.size() + l] =
            t.best_lane(net, static_cast<int>(r), net.lanes[l].edge, static_cast<int>(l));
  return t;
}

}  // namespace fastsim
