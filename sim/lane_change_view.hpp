// What the lane-change phase knows about one vehicle before its edge's pass starts (filled by
// prepare_lane_changes, sim/lane_change_prepass.hpp): leaders and LC2013's anticipated speeds on the own
// lane and towards both neighbours. Plain columns, so that the world can hold one per slot.
#pragma once

namespace fastsim {

struct LaneChangeView {
  int own_lead = -1;  // slot, -1 if none within the look-around
  double own_gap_m = 0.0;
  int lead[2] = {-1, -1};  // on the right [0] and left [1] neighbour lane
  double lead_gap_m[2] = {0.0, 0.0};
  double this_v[2] = {0.0, 0.0};   // anticipated speed on the own lane, seen from each direction
  double neigh_v[2] = {0.0, 0.0};  // anticipated speed on the neighbour lane
  bool left_shares_own_v = false;  // this_v[1] is this_v[0] (same accelerating flag)
};

}  // namespace fastsim
