// The phases of one simulation step, in SUMO's order. Each is a free function in its own file (in the
// room of its concept: step/, junctions/, lane_change/):
//   switch_signals -> plan_speeds -> decide_junctions -> move_vehicles -> change_lanes -> insert_vehicles -> remove_arrived
#pragma once
#include <array>

#include "sim/junctions/signals.hpp"
#include "sim/step/world.hpp"

namespace fastsim {

// (switch_signals, sim/junctions/signals.hpp: static signal programs advance to the current time.)
// Every vehicle plans its next speed from the previous state: car following (leaders across lane
// ends), stops at dead ends and closed links, zipper merging, cooperation requests, commands.
void plan_speeds(World& w);
// Per vehicle approaching a closed link: the wait speed instead of the pass speed.
void decide_junctions(World& w);
// Euler update (the new speed holds for the whole step), lane transitions along the route.
void move_vehicles(World& w);
// LC2013-like lane changes on the moved state, most downstream first, right before left.
void change_lanes(World& w);
// Waiting vehicles enter from their entry's FIFO backlog: best lane, highest safe speed.
void insert_vehicles(World& w);
// Vehicles that passed their route's end leave; their exit time is recorded.
void remove_arrived(World& w);

// The step's phases in order, by name: step() runs them; fastsim-bench times them one by one.
struct StepPhase {
  const char* name;
  void (*run)(World&);
};
inline constexpr std::array<StepPhase, 7> kStepPhases = {{{"switch_signals", switch_signals},
                                                          {"plan_speeds", plan_speeds},
                                                          {"decide_junctions", decide_junctions},
                                                          {"move_vehicles", move_vehicles},
                                                          {"change_lanes", change_lanes},
                                                          {"insert_vehicles", insert_vehicles},
                                                          {"remove_arrived", remove_arrived}}};

// Counts overlapping pairs on every lane and across lane ends (into w.stats.collisions).
long long count_overlaps(const World& w);

}  // namespace fastsim
