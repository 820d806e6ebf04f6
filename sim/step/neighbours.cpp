// Neighbour look-up by binary search in the per-lane order.
#include "sim/step/neighbours.hpp"

#include <algorithm>

namespace fastsim {

Neighbour leader_ahead(const World& w, int route, int lane, double front_pos, double max_dist_m, int exclude) {
  const std::vector<int>& lv = w.lane_vehicles[lane];
  auto it = std::upper_bound(lv.begin(), lv.end(), front_pos, [&](double p, int o) { return p < w.pos_m[o]; });
  while (it != lv.end() && *it == exclude) ++it;
  if (it != lv.end()) return {*it, w.pos_m[*it] - w.length_m[*it] - front_pos};
  double seen = w.net.lanes[lane].length_m - front_pos;
  int cur = lane;
  while (seen < max_dist_m) {
    const RouteStep& st = w.routes.step(route, cur);
    if (st.next_lane < 0) break;
    cur = st.next_lane;
    for (int o : w.lane_vehicles[cur])
      if (o != exclude) return {o, seen + w.pos_m[o] - w.length_m[o]};
    seen += w.net.lanes[cur].length_m;
  }
  return {};
}

namespace {

void follower_upstream(const World& w, int lane, double dist_before, double max_dist_m, int exclude, int depth,
                       Neighbour& best) {
  // dist_before: distance from the start of `lane` to the asking vehicle's back.
  constexpr int kMaxDepth = 4;  // normal lane -> internal lane(s) -> normal lane is at most 3 hops
  if (dist_before > max_dist_m || depth > kMaxDepth) return;
  for (int in : w.net.lanes[lane].incoming) {
    const std::vector<int>& lv = w.lane_vehicles[in];
    int found = -1;
    for (auto it = lv.rbegin(); it != lv.rend(); ++it)
      if (*it != exclude) {
        found = *it;
        break;
      }
    if (found >= 0) {
      const double gap = dist_before + w.net.lanes[in].length_m - w.pos_m[found];
      if (gap < best.gap_m) best = {found, gap};
    } else {
      follower_upstream(w, in, dist_before + w.net.lanes[in].length_m, max_dist_m, exclude, depth + 1, best);
    }
  }
}

}  // namespace

Neighbour follower_behind(const World& w, int lane, double front_pos, double back_pos, double max_dist_m, int exclude) {
  const std::vector<int>& lv = w.lane_vehicles[lane];
  auto it = std::upper_bound(lv.begin(), lv.end(), front_pos, [&](double p, int o) { return p < w.pos_m[o]; });
  while (it != lv.begin()) {
    --it;
    if (*it != exclude) return {*it, back_pos - w.pos_m[*it]};
  }
  Neighbour best;
  follower_upstream(w, lane, back_pos, max_dist_m, exclude, 0, best);
  return best;
}

}  // namespace fastsim
