// The movements of a map's intersections (SPEC 8's CVTSC): each (incoming edge, outgoing edge) pair
// through a junction that more than one normal edge enters, with the links a virtual signal of the
// movement switches and what its state token shows (its stop line, heading and turn).
#pragma once
#include <vector>

#include "sim/net/network.hpp"

namespace fastsim::rl {

struct Movement {
  int junction = -1;
  int from_edge = -1, to_edge = -1;
  std::vector<int> links;  // every lane's link of the movement
  Point stop_line;         // the end of the first link's incoming lane
  double heading_rad = 0.0;
  int turn = 0;  // -1 right, 0 straight, +1 left
};

// In junction order, then by incoming and outgoing edge index; empty when no junction has two
// incoming edges (the lane drop's merges lie inside one edge pair each).
std::vector<Movement> junction_movements(const Network& net);

}  // namespace fastsim::rl
