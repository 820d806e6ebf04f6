// What the lane-change phase knows about one vehicle before its edge's pass starts (filled by
// prepare_lane_changes, sim/lane_change/lane_change_prepass.hpp): leaders and LC2013's anticipated speeds on the own
// lane and towards both neighbours. Plain columns, so that the world can hold one per slot.
#pragma once

namespace fastsim {

// Anticipated speeds on the own lane and on a neighbour lane (LC2013: "acceleratingLeader" when either
// leader accelerates). Lengths are SUMO's bestLanes lengths from the lane start.
struct LaneSpeeds {
  double this_v = 0.0, neigh_v = 0.0;
};

struct LaneChangeView {
  int own_lead = -1;  // slot, -1 if none within the look-around
  double own_gap_m = 0.0;
  int lead[2] = {-1, -1};  // on the right [0] and left [1] neighbour lane
  double lead_gap_m[2] = {0.0, 0.0};
  LaneSpeeds speeds[2];             // towards the right [0] and left [1] neighbour
  bool left_shares_own_v = false;  // speeds[1].this_v is speeds[0].this_v (same accelerating flag)
};

}  // namespace fastsim
