// Phase 5: insertion from the per-entry FIFO backlogs, as SUMO's departLane="best" departSpeed="max":
// among the lanes with the longest continuation on the route, the one whose last vehicle is farthest
// from the entry; the
// highest speed (up to speed limit x speedFactor) that keeps the secure gap to the leader.
#include <algorithm>
#include <cmath>

#include "sim/step/neighbours.hpp"
#include "sim/step/phases.hpp"

namespace fastsim {
namespace {

constexpr double kInsertionLookAhead_m = 250.0;  // far enough to see a queue reaching back to the entry
constexpr int kInsertionSafetyIterations = 8;    // each lowers the speed by the overshoot of the last
constexpr double kInsertionMarginFactor = 0.5;   // keep minGap / 2 (the invariant of SPEC 2) in that step

// IDM's insertion margin: the speed lowered until one reaction step at the model's next speed ends
// behind a leader stopping as hard as it can (emergencyDecel), minGap / 2 clear.
double idm_insertion_margin(const World& w, const CarFollowParams& p, const VehicleType& type, int leader,
                            double bumper_gap, double v, double v0) {
  const double dt = w.cfg.step_length_s;
  const double e_lead = w.type_of(leader).emergency_decel_mps2;
  const double leader_emergency_stop = brake_gap_euler(w.speed_mps[leader], e_lead, 0.0, dt);
  v = std::min(v, safe_stop_speed_euler(bumper_gap + leader_emergency_stop, type.emergency_decel_mps2, dt, dt));
  const double leader_next = std::max(0.0, w.speed_mps[leader] - e_lead * dt);
  for (int k = 0; k < kInsertionSafetyIterations && v > 0.0; ++k) {
    const double v_next = cf_follow_speed(p, v, w.speed_mps[leader], w.type_of(leader).decel_mps2, bumper_gap, v0, dt);
    const double room = bumper_gap - kInsertionMarginFactor * type.min_gap_m + leader_next * dt;
    if (v_next * dt <= room) break;
    v = std::max(0.0, v - (v_next * dt - room) / dt);
  }
  return v;
}

// Tries to insert one trip now; false when no lane has room (the trip stays in the backlog).
bool try_insert(World& w, int trip_id) {
  const TripSpec& spec = w.trips.spec[trip_id];
  const int route = spec.route;
  const int edge = w.sc.routes[route].edges.front();
  const VehicleType& type = w.types[static_cast<int>(spec.kind)];
  const CarFollowParams& p = w.cf[static_cast<int>(spec.kind)];
  const double dt = w.cfg.step_length_s;
  double best_cont = -1.0;
  for (int l : w.net.edges[edge].lanes) best_cont = std::max(best_cont, w.routes.continuation(route, l));
  // SUMO's departLane="best" (MSEdge::getFreeLane over the best lanes): the lane whose last vehicle
  // stands farthest ahead of the departure position (an empty lane: its length), the rightmost on ties;
  // only the departure lane itself counts, not what lies beyond it. If no lane leaves room ahead of the
  // departure position, the least occupied one (brutto: lengths plus minGaps).
  int chosen = -1, least_occupied = -1;
  double chosen_room = 0.0, least_occupancy = 0.0;
  for (int l : w.net.edges[edge].lanes) {
    if (w.routes.continuation(route, l) < best_cont - kSameContinuation_m) continue;
    const double pos = std::min(type.length_m + 0.1, w.net.lanes[l].length_m);  // departPos="base"
    const std::vector<int>& lv = w.lane_vehicles[l];
    const double room = (lv.empty() ? w.net.lanes[l].length_m : w.pos_m[lv.front()]) - pos;
    if (room > chosen_room) {
      chosen = l;
      chosen_room = room;
    }
    double occupancy = 0.0;
    for (int j : lv) occupancy += w.length_m[j] + w.type_of(j).min_gap_m;
    if (least_occupied < 0 || occupancy < least_occupancy) {
      least_occupied = l;
      least_occupancy = occupancy;
    }
  }
  if (chosen < 0) chosen = least_occupied;
  if (chosen < 0) return false;
  const double pos = std::min(type.length_m + 0.1, w.net.lanes[chosen].length_m);
  const Neighbour chosen_leader = leader_ahead(w, route, chosen, 0.0, kInsertionLookAhead_m, -1);
  double v = w.net.lanes[chosen].speed_mps * spec.speed_factor;
  if (chosen_leader.slot >= 0) {
    const double net_gap = chosen_leader.gap_m - pos - type.min_gap_m;
    if (net_gap < 0.0) return false;
    const int leader = chosen_leader.slot;
    v = cf_insertion_follow_speed(p, v, net_gap, w.speed_mps[leader], w.type_of(leader).decel_mps2, v, dt);
    // IDM: close behind a leader, also survive its emergency stop with one step of reaction (our addition
    // to SUMO's check: IDM leaders at the tail of a stop-and-go queue do brake at emergencyDecel, and an
    // insertion a few metres behind such a leader at its IDM secure gap could not avoid it). Krauss
    // inserts at SUMO's speed: its secure gap already holds a leader braking at decel.
    if (p.model == CarFollowModel::Idm)
      v = idm_insertion_margin(w, p, type, leader, chosen_leader.gap_m - pos, v,
                               w.net.lanes[chosen].speed_mps * spec.speed_factor);
  }
  // Be able to stop before a dead end of the route ahead.
  const double cont = w.routes.continuation(route, chosen);
  if (cont < kExitContinuation_m)
    v = std::min(v, cf_insertion_speed(p, std::max(0.0, cont - pos), 0.0, type.decel_mps2, dt));
  return w.add_vehicle(trip_id, chosen, pos, v) >= 0;
}

}  // namespace

void insert_vehicles(World& w) {
  for (size_t e = 0; e < w.entry_trips.size(); ++e) {
    const std::vector<int>& queue = w.entry_trips[e];
    int& cursor = w.entry_cursor[e];
    while (cursor < static_cast<int>(queue.size()) && w.trips.spec[queue[cursor]].scheduled_s <= w.time_s + 1e-9) {
      if (!try_insert(w, queue[cursor])) break;
      ++cursor;
      ++w.stats.inserted;
    }
  }
}

}  // namespace fastsim
