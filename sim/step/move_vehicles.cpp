// Phase 3: Euler position update x += v' dt with the planned speed, then lane transitions along the
// route; the per-lane order is rebuilt from the moved positions.
#include <algorithm>

#include "sim/step/phases.hpp"

namespace fastsim {

void move_vehicles(World& w) {
  const double dt = w.cfg.step_length_s;
  for (int i = 0; i < w.capacity; ++i) {
    if (!w.alive[i]) continue;
    const double v_new = w.v_next_mps[i];
    w.accel_mps2[i] = (v_new - w.speed_mps[i]) / dt;
    w.speed_mps[i] = v_new;
    constexpr double kHaltingSpeed_mps = 0.1;  // SUMO: waiting means at most this speed
    w.waiting_s[i] = v_new <= kHaltingSpeed_mps ? w.waiting_s[i] + dt : 0.0;
    w.pos_m[i] += v_new * dt;
    w.changed_lane[i] = 0;
    w.stats.speed_sum_mps += v_new;
    ++w.stats.vehicle_steps;
    while (w.pos_m[i] > w.net.lanes[w.lane[i]].length_m) {
      const RouteStep& st = w.routes.step(w.route[i], w.lane[i]);
      if (st.next_lane == kRouteExit) {
        w.arrived[i] = 1;
        break;
      }
      if (st.next_lane < 0) {  // planning stops vehicles at dead ends; driving past one is a bug
        ++w.stats.dead_end_overruns;
        w.pos_m[i] = w.net.lanes[w.lane[i]].length_m;
        w.speed_mps[i] = 0.0;
        break;
      }
      w.pos_m[i] -= w.net.lanes[w.lane[i]].length_m;
      w.back_lane[i] = w.lane[i];
      if (!w.net.lanes[w.lane[i]].internal && w.net.lanes[st.next_lane].internal) {
        w.junction_entry_s[i] = w.time_s;
        w.conflict_entry_s[i] = w.net.internal_junction_link(st.link) >= 0 ? kNotYet_s : w.time_s;
        w.entry_yielded[i] = 0;
      } else if (w.net.lanes[w.lane[i]].internal && w.net.lanes[st.next_lane].internal) {
        w.conflict_entry_s[i] = w.time_s;  // past a split left turn's internal junction
        w.entry_yielded[i] = 0;            // SUMO restores the entry time there (NeverYield)
      }
      w.lane[i] = st.next_lane;
    }
  }
  // The new order from the old one (a vehicle that moved on joins its next lane in the order it had), so
  // that sorting has next to nothing left to do. Vehicles never share a position on a lane (that is an
  // overlap), so the sorted order is unique.
  for (auto& lv : w.lane_vehicles_next) lv.clear();
  for (const std::vector<int>& lv : w.lane_vehicles)
    for (const int i : lv) w.lane_vehicles_next[w.lane[i]].push_back(i);
  std::swap(w.lane_vehicles, w.lane_vehicles_next);
  for (size_t l = 0; l < w.lane_vehicles.size(); ++l) w.sort_lane(static_cast<int>(l));
  w.stats.collisions += count_overlaps(w);
}

long long count_overlaps(const World& w) {
  long long n = 0;
  for (size_t l = 0; l < w.lane_vehicles.size(); ++l) {
    const std::vector<int>& lv = w.lane_vehicles[l];
    for (size_t k = 1; k < lv.size(); ++k) {
      const int f = lv[k - 1], ld = lv[k];
      if (w.pos_m[ld] - w.length_m[ld] - w.pos_m[f] < 0.0) ++n;
    }
    // The front vehicle against the first vehicle of the lane its route enters next.
    if (lv.empty()) continue;
    const int f = lv.back();
    if (w.arrived[f]) continue;
    const RouteStep& st = w.routes.step(w.route[f], static_cast<int>(l));
    if (st.next_lane < 0 || w.lane_vehicles[st.next_lane].empty()) continue;
    const int ld = w.lane_vehicles[st.next_lane].front();
    if (w.net.lanes[l].length_m - w.pos_m[f] + w.pos_m[ld] - w.length_m[ld] < 0.0) ++n;
  }
  return n;
}

}  // namespace fastsim
