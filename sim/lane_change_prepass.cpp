// The lane-change pre-pass of one edge (see sim/lane_change_prepass.hpp).
#include "sim/lane_change_prepass.hpp"

#include "sim/lane_change_wants.hpp"
#include "sim/neighbours.hpp"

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
      const bool own_accelerating = own.slot >= 0 && w.accel_mps2[own.slot] > 0.0;
      double* own_v[2] = {nullptr, nullptr};  // per accelerating flag: where it is computed
      bool acc_of[2] = {false, false};
      for (int d = 0; d < 2; ++d) {
        const int n = neighbour[d];
        if (n < 0) continue;
        const std::vector<int>& nv = w.lane_vehicles[n];
        // The first vehicle ahead on the neighbour lane, or beyond its end (as leader_ahead finds it).
        Neighbour lead;
        if (cursor[d] < nv.size()) {
          const int j = nv[cursor[d]];
          lead = {j, w.pos_m[j] - w.length_m[j] - pos};
        } else {
          lead = leader_ahead(w, route, n, pos, kNeighbourLookAround_m, i);
        }
        view.lead[d] = lead.slot;
        view.lead_gap_m[d] = lead.gap_m;
        const bool accelerating = own_accelerating || (lead.slot >= 0 && w.accel_mps2[lead.slot] > 0.0);
        acc_of[d] = accelerating;
        queue.add(i, lead, w.routes.best_lanes_length(route, n), accelerating, &view.neigh_v[d]);
        if (!own_v[accelerating]) {
          own_v[accelerating] = &view.this_v[d];
          queue.add(i, own, w.routes.best_lanes_length(route, l), accelerating, own_v[accelerating]);
        }
      }
      // The left direction shares the right one's own-lane speed when their flags agree (copied below).
      view.left_shares_own_v = neighbour[0] >= 0 && neighbour[1] >= 0 && acc_of[0] == acc_of[1];
    }
  }
  queue.flush();
  for (int l : edge.lanes)
    for (const int i : w.lane_vehicles[l]) {
      LaneChangeView& view = w.lc_view[i];
      if (!w.arrived[i] && !w.changed_lane[i] && view.left_shares_own_v) view.this_v[1] = view.this_v[0];
    }
}

}  // namespace fastsim
