// The state tensors of SPEC §5 from a simulator-neutral table of vehicles, so that fastsim's env and
// the SUMO side of validation (issue 21: a policy driving SUMO's AVs) build them with the same code:
// each side only reports, per vehicle in state-row order, its lane, position, speed, signal, type,
// AV slot and route.
#pragma once
#include <cstdint>

#include "rl/env_config.hpp"
#include "sim/net/network.hpp"
#include "sim/net/route_table.hpp"
#include "rl/rl_scenario.hpp"

namespace fastsim::rl {

// Views into caller-owned buffers for one environment (row-major):
// state_mask [C], features [C x 8], av_mask [N], av_row [N] (row of the slot's AV, -1 if none),
// obs_mask [N x C], action_mask [N x 6].
struct ObsView {
  float* state_mask = nullptr;
  float* features = nullptr;
  float* av_mask = nullptr;
  int32_t* av_row = nullptr;
  float* obs_mask = nullptr;
  float* action_mask = nullptr;
};

// One vehicle as a simulator reports it.
struct VehicleView {
  int lane = -1;           // lane index of the network (SUMO's lane ids map onto it one to one)
  double pos_m = 0.0;      // of its front, along the lane
  double speed_mps = 0.0;
  int turn_signal = 0;     // -1 right, 0 none, +1 left
  bool is_av = false;
  int av_slot = -1;        // the activated AV's slot (stable while it stays activated), -1 otherwise
  double av_age_s = 0.0;   // AVs: seconds since it entered the road
  int route = -1;          // index into the scenario's routes (for the lane actions' mask)
};

// The lane a lane action of a vehicle on `lane` following `route` moves it to (dir +1 left, -1
// right), or -1: only towards a lane that continues the route at least as well, or towards the
// route's best lane; never from a junction-internal lane.
int lane_action_target(const Network& net, const RouteTable& routes, int lane, int route, int dir);
bool action_allowed(const Network& net, const RouteTable& routes, int lane, int route, int action);

// Writes every tensor of `out` for the first C of `n` vehicles (the rest are not observed). xy:
// scratch of C points.
void build_observation(const RlMap& map, const RouteTable& routes, const VehicleView* vehicles, int n,
                       double obs_range_m, const ObsView& out, Point* xy);

}  // namespace fastsim::rl
