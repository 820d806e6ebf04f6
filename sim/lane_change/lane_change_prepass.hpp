// Before an edge's lane-change pass: every vehicle's leaders on its own and both neighbour lanes and
// its anticipated speeds (LC2013) towards both neighbours, for the whole edge at once: leaders by walking
// the position-sorted lanes side by side, IDM integrations batched per vehicle type (AnticipationQueue,
// kFollowBatch at a time). A view stays exact while neither of its lanes has changed in the pass
// (World::lane_touched); the pass then uses it instead of searching and integrating vehicle by vehicle.
#pragma once
#include "sim/step/world.hpp"

namespace fastsim {

void prepare_lane_changes(World& w, const Edge& edge);

}  // namespace fastsim
