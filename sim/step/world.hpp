// The mutable simulation state of one environment: vehicle columns (structure of arrays, indexed by
// slot), per-lane ordering, per-entry insertion backlogs and the trip records used for metrics.
// The network, scenario and route table are shared const& by every world.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sim/models/car_following.hpp"
#include "sim/traffic/demand.hpp"
#include "sim/lane_change/lane_change_view.hpp"
#include "sim/net/network.hpp"
#include "sim/common/rng.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "sim/models/vehicle_type.hpp"

namespace fastsim {

constexpr double kNoCap = std::numeric_limits<double>::infinity();
constexpr double kNotYet_s = std::numeric_limits<double>::infinity();  // a time that has not come yet

struct SimConfig {
  double step_length_s = 1.0;                       // 1, 0.5, 0.25 or 0.1
  double zipper_visibility_m = 100.0;               // SUMO's visibility on zipper links
  // Of every vehicle type. Krauss: SUMO's default and the paper's human drivers; under it the
  // bottlenecks show the congestion (capacity drop) the controllers relieve.
  CarFollowModel car_follow = CarFollowModel::Krauss;
  // Krauss dawdling of every type; < 0: each type's own (0.5). 0 makes the drivers deterministic, for
  // scenes compared with SUMO step by step.
  double sigma = -1.0;
};

// The vehicle types of a world with this configuration (also what a .rou.xml export of it declares).
std::array<VehicleType, kNumVehicleKinds> world_types(const SimConfig& cfg);

// Checks a step length against the allowed values; throws InputError otherwise.
void check_step_length(double dt);

struct StepStats {
  long long inserted = 0;
  long long left = 0;
  long long collisions = 0;         // pairs overlapping on a lane after a phase (must stay 0)
  long long dead_end_overruns = 0;  // a vehicle driving past a dead end (must stay 0)
  double speed_sum_mps = 0.0;       // over vehicle-steps, for the mean speed
  long long vehicle_steps = 0;
};

// Per scheduled vehicle, for metrics; -1 marks "not yet".
struct TripRecords {
  std::vector<TripSpec> spec;
  std::vector<double> inserted_s;
  std::vector<double> exit_s;
};

// The vehicle columns, indexed by slot, in groups. Each group lists every column once with the value a
// slot starts from (`each_column`): the world sizes all of them from that list and add_vehicle resets a
// reused slot from it, so a new column is declared and listed in one place (a test checks that every
// column is listed and reset).

// Who the vehicle is and where: identity, kinematics, lane order.
struct VehicleColumns {
  std::vector<uint8_t> alive;
  std::vector<int> trip;  // index into trips
  std::vector<int> route;
  std::vector<uint8_t> kind;  // VehicleKind
  std::vector<int> lane;
  std::vector<double> pos_m;  // front bumper along the lane
  std::vector<double> speed_mps;
  std::vector<double> accel_mps2;
  std::vector<double> length_m;
  std::vector<double> speed_factor;
  std::vector<int> back_lane;  // the lane it entered its lane from, where its back may still hang (-1: none)
  std::vector<int> rank;       // index in lane_vehicles[lane]
  std::vector<double> waiting_s;  // consecutive time at <= 0.1 m/s (SUMO's waiting time, impatience)
  std::vector<uint8_t> arrived;   // passed the end of its route this step

  template <class F>
  void each_column(F&& f) {
    f(alive, uint8_t{0});
    f(trip, -1);
    f(route, 0);
    f(kind, uint8_t{0});
    f(lane, -1);
    f(pos_m, 0.0);
    f(speed_mps, 0.0);
    f(accel_mps2, 0.0);
    f(length_m, 0.0);
    f(speed_factor, 1.0);
    f(back_lane, -1);
    f(rank, -1);
    f(waiting_s, 0.0);
    f(arrived, uint8_t{0});
  }
};

// LC2013's state between steps, and the requests between vehicles consumed by the next plan.
struct LaneChangeColumns {
  std::vector<double> lookahead_speed_mps;  // slowly decaying maximum of the own speed (LC2013)
  std::vector<double> speed_gain_prob;      // > 0: left is better, < 0: right is better
  std::vector<double> keep_right_prob;
  std::vector<int8_t> turn_signal;          // -1 right, 0 none, +1 left
  std::vector<int8_t> route_signal;         // the next turn of the route within signalling distance
  std::vector<uint8_t> changed_lane;        // changed lane this step (at most one change)
  std::vector<double> coop_speed_mps;         // speed advice from lane-change negotiation, for the next step
  std::vector<int8_t> blocking_follower_dir;  // blocks an urgent changer going this way (this pass only)

  template <class F>
  void each_column(F&& f) {
    f(lookahead_speed_mps, 0.0);
    f(speed_gain_prob, 0.0);
    f(keep_right_prob, 0.0);
    f(turn_signal, int8_t{0});
    f(route_signal, int8_t{0});
    f(changed_lane, uint8_t{0});
    f(coop_speed_mps, kNoCap);
    f(blocking_follower_dir, int8_t{0});
  }
};

// The planning results of the current step (plan_speeds, decide_junctions, move_vehicles).
struct PlanColumns {
  std::vector<double> v_pass_mps;  // speed if every link ahead may be passed
  std::vector<double> v_wait_mps;  // speed if the first closed link ahead must be respected
  std::vector<int> wait_link;      // that link, -1 if none within look-ahead
  std::vector<double> v_next_mps;
  std::vector<double> lane_leader_follow_mps;  // the car-following speed behind the lane leader (batched)

  template <class F>
  void each_column(F&& f) {
    f(v_pass_mps, 0.0);
    f(v_wait_mps, 0.0);
    f(wait_link, -1);
    f(v_next_mps, 0.0);
    f(lane_leader_follow_mps, 0.0);
  }
};

// At junctions: the approach announced at the next link that needs a decision, and the vehicle's
// history inside the junction (who leads inside, blockage).
struct JunctionColumns {
  std::vector<int> approach_link;       // the first link ahead that needs a decision (zipper, yield), -1 if none
  std::vector<double> approach_dist_m;  // distance from the front bumper to it
  // The approach announced at that link (SUMO's ApproachingVehicleInformation), from which the
  // junction decision compares vehicles: times relative to the step start, rounded to SUMO's ms.
  std::vector<double> approach_arrival_s;
  std::vector<double> approach_leave_s;
  std::vector<double> approach_arrival_speed_mps;
  std::vector<double> approach_leave_speed_mps;
  std::vector<double> approach_v_stop_mps;  // the speed that stops at that link's stop line
  std::vector<double> approach_cap_mps;     // leaders before the link bound the announced arrival speed
  std::vector<uint8_t> approach_can_stop;   // it could still stop before that link (SUMO: arrivalSpeedBraking 0)
  // The distance the announced window is measured to: the link, or for a split left turn the internal
  // junction inside (its foes yield to it there), used by the foes' impatience.
  std::vector<double> approach_window_dist_m;
  std::vector<double> junction_entry_s;  // when it last entered a junction's internal lanes (who leads inside)
  // When it entered the junction's conflict area: with the junction for most links, at its internal
  // junction for a split left turn (SUMO's myJunctionConflictEntryTime).
  std::vector<double> conflict_entry_s;
  // Stopped inside the junction by a junction leader that has waited over 5 s: it withdraws its request
  // (plan_speeds), and from the junction decisions on its entry times no longer count against others
  // (SUMO's JUNCTION_BLOCKAGE_TIME and myJunctionEntryTime = SUMOTime_MAX), until its next entry.
  std::vector<uint8_t> blocked_inside;
  std::vector<uint8_t> entry_yielded;

  template <class F>
  void each_column(F&& f) {
    f(approach_link, -1);
    f(approach_dist_m, 0.0);
    f(approach_arrival_s, 0.0);
    f(approach_leave_s, 0.0);
    f(approach_arrival_speed_mps, 0.0);
    f(approach_leave_speed_mps, 0.0);
    f(approach_v_stop_mps, 0.0);
    f(approach_cap_mps, kNoCap);
    f(approach_can_stop, uint8_t{0});
    f(approach_window_dist_m, 0.0);
    f(junction_entry_s, 0.0);
    f(conflict_entry_s, 0.0);
    f(blocked_inside, uint8_t{0});
    f(entry_yielded, uint8_t{0});
  }
};

// Commands (TraCI-like): what a controller set for the vehicle.
struct CommandColumns {
  std::vector<uint8_t> policy_controlled;  // speed-gain and keep-right replaced by a controller
  std::vector<double> speed_cap_mps;
  std::vector<int8_t> lc_request_dir;
  std::vector<double> lc_request_until_s;

  template <class F>
  void each_column(F&& f) {
    f(policy_controlled, uint8_t{0});
    f(speed_cap_mps, kNoCap);
    f(lc_request_dir, int8_t{0});
    f(lc_request_until_s, 0.0);
  }
};

struct World : VehicleColumns, LaneChangeColumns, PlanColumns, JunctionColumns, CommandColumns {
  World(const Network& net, const Scenario& sc, const RouteTable& routes, SimConfig cfg = {});

  // Starts a new episode with these trips (sorted by scheduled time); keeps all capacity. The seed
  // drives the episode's in-step randomness (Krauss dawdling).
  void reset(const std::vector<TripSpec>& trips, uint64_t rng_seed = 0);

  const Network& net;
  const Scenario& sc;
  const RouteTable& routes;
  SimConfig cfg;
  std::array<VehicleType, kNumVehicleKinds> types;
  std::array<CarFollowParams, kNumVehicleKinds> cf;
  Rng rng;  // in-step randomness, reseeded by reset()
  // LC2013's per-step decay of the speed-gain wish (0.5^dt, and 0.8^dt when both lanes are equally fast)
  double sg_decay = 0.5, sg_decay_equal = 0.8;

  double time_s = 0.0;
  long long step_index = 0;
  StepStats stats;
  TripRecords trips;

  // --- vehicle columns, indexed by slot: the groups above, and the free slots ---
  int capacity = 0;
  // Calls f(column, the value a slot starts from) for every vehicle column of every group.
  template <class F>
  void each_vehicle_column(F&& f) {
    VehicleColumns::each_column(f);
    LaneChangeColumns::each_column(f);
    PlanColumns::each_column(f);
    JunctionColumns::each_column(f);
    CommandColumns::each_column(f);
  }
  std::vector<int> free_slots;

  // --- per lane: slots ordered by position, back of the lane first ---
  std::vector<std::vector<int>> lane_vehicles;
  std::vector<std::vector<int>> lane_vehicles_next;  // the move phase rebuilds the order here, then swaps

  // --- signals (sim/junctions/signals.hpp): per link what its light shows; per light its program position ---
  std::vector<SignalState> link_signal;
  std::vector<int> signal_phase;          // current phase of each light's static program
  std::vector<double> signal_phase_end_s; // when that phase ends
  std::vector<uint8_t> signal_external;   // a controller set the state: the program no longer runs
  std::vector<std::string> signal_state;  // the state string each light shows
  // per link: a virtual signal that only automated vehicles obey (set_av_stop), 1 = stop
  std::vector<uint8_t> link_av_stop;

  // --- per entry: trips in scheduled order and the next one to insert ---
  std::vector<std::vector<int>> entry_trips;
  std::vector<int> entry_cursor;

  // trips that left the map in the last step (what a caller counts per step), capacity reserved
  std::vector<int> released_last_step;

  // scratch for the phases (no allocation per step)
  std::vector<int> scratch;
  std::vector<double> scratch_mps;
  // per lane, during the lane-change pass: the latest and the first vehicle whose urgent change onto
  // this lane was blocked (LC2013's lastBlocked / firstBlocked), -1 if none
  std::vector<int> last_blocked, first_blocked;
  // per lane, during the lane-change pass: length + minGap of all its vehicles (brutto), and of those
  // already processed in this pass (downstream of the candidate; SUMO's changer "dens")
  std::vector<double> lane_brutto_m, lane_dens_m;
  // per slot: leaders and anticipated speeds computed for a whole edge before its pass; per lane: a
  // vehicle entered or left it in this pass (the views of vehicles on or next to it are stale)
  std::vector<LaneChangeView> lc_view;
  std::vector<uint8_t> lane_touched;

  const VehicleType& type_of(int slot) const { return types[kind[slot]]; }
  const CarFollowParams& cf_of(int slot) const { return cf[kind[slot]]; }
  double max_speed(int slot) const { return net.lanes[lane[slot]].speed_mps * speed_factor[slot]; }
  // Desired speed inside interaction terms (leaders, stops): capped, but never below the current speed,
  // so that a speed cap brakes through the comfortable free-road term and not through a leader term.
  double follow_v0(int slot) const {
    const double vm = max_speed(slot);
    return std::min(vm, std::max(speed_cap_mps[slot], speed_mps[slot]));
  }
  int num_present() const { return capacity - static_cast<int>(free_slots.size()); }
  int num_waiting() const;  // scheduled so far and not yet inserted

  int add_vehicle(int trip_id, int lane, double pos, double speed);  // returns the slot, -1 when full
  // Places a vehicle directly (scripted scenarios, like TraCI's Vehicle.add + moveTo): a trip record is
  // appended, scheduled and inserted now. Returns the slot; throws InputError when the world is full.
  int spawn_vehicle(int route, VehicleKind kind, int lane, double pos, double speed, double speed_factor = 1.0);
  void remove_vehicle(int slot);
  void sort_lane(int lane);  // restores the position order of one lane and its ranks
};

// Commands, the only way controllers act on the world.
void set_speed_cap(World& w, int slot, double cap_mps);                    // kNoCap clears
void request_lane_change(World& w, int slot, int dir, double duration_s);  // dir -1 right, +1 left

}  // namespace fastsim
