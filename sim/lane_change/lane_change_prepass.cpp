// The lane-change pre-pass of one edge (see sim/lane_change/lane_change_prepass.hpp).
#include "sim/lane_change/lane_change_prepass.hpp"

#include "sim/lane_change/lane_change_wants.hpp"
#include "sim/step/neighbours.hpp"

namespace fastsim {

void prepare_lane_changes(World& w, const Edge& edge) {
  AnticipationQueue queue(w);
  for (int l : edge.lanes) {
    w.lane_touched[l] = 0;
    const std::vector<int>& on_lane = w.lane_vehicles[l];
    const int neighbour[2] = {lc_neighbour(w, l, -1), lc_neighbour(w, l, 1)};
    size_t cursor[2] = {0, 0};  // per neighbour lane: its first vehicle ahead of the current one
    for (const int i : on_lane) {
      const double pos = w.pos_m[i];
      const int route = w.route[i];
      for (int d = 0; d < 2; ++d) {
        if (neighbour[d] < 0) continue;
        const std::vector<int>& nv = w.lane_vehicles[neighbour[d]];
        while (cursor[d] < nv.size() && !(pos < w.pos_m[nv[cursor[d]]])) ++cursor[d];
      }
      if (w.arrived[i] || w.changed_lane[i]) continue;  // not considered in this pass
      LaneChangeView& view = w.lc_view[i];
      const Neighbour own = own_lane_leader(w, i);
      view.own_lead = own.slot;
      view.own_gap_m = own.gap_m;
      Neighbour lead[2];
      for (int d = 0; d < 2; ++d) {
        const int n = neighbour[d];
        if (n < 0) continue;
        const std::vector<int>& nv = w.lane_vehicles[n];
        // The first vehicle ahead on the neighbour lane, or beyond its end (as leader_ahead finds it).
        if (cursor[d] < nv.size()) {
          const int j = nv[cursor[d]];
          lead[d] = {j, w.pos_m[j] - w.length_m[j] - pos};
        } else {
          lead[d] = leader_ahead(w, route, n, pos, kNeighbourLookAround_m, i);
        }
        view.lead[d] = lead[d].slot;
        view.lead_gap_m[d] = lead[d].gap_m;
      }
      view.left_shares_own_v = queue_lane_speeds(queue, w, i, neighbour, own, lead, view.speeds);
    }
  }
  queue.flush();
  for (int l : edge.lanes)
    for (const int i : w.lane_vehicles[l]) {
      LaneChangeView& view = w.lc_view[i];
      if (!w.arrived[i] && !w.changed_lane[i] && view.left_shares_own_v) view.speeds[1].this_v = view.speeds[0].this_v;
    }
}

}  // namespace fastsim
