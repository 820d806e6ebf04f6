// An induction loop (SUMO's E1 detector) at a point of a lane. Read after each step: the share of the
// step during which a vehicle covered the point (occupancy, %; SUMO's getLastStepOccupancy) and the
// vehicles whose front crossed it. Within a step a vehicle moves at its new speed (the Euler update),
// so the covered time follows from its positions at the start and the end of the step. The occupancy
// is SUMO's, quirk included: a vehicle that entered in an earlier step adds nothing to the step in
// which it leaves (induction_loop.cpp).
#pragma once
#include <string>

#include "sim/step/world.hpp"

namespace fastsim {

struct InductionLoop {
  int lane = -1;
  double pos_m = 0.0;
};

struct LoopReading {
  double occupancy_pct = 0.0;
  int entered = 0;
};

// The loop at `pos_m` of lane `lane_id`. Throws InputError (naming `where`) when the lane does not
// exist or the point is too close to the lane's end: a vehicle whose front moves on to the next lane
// within a step would then still cover it unseen (a point at least the longest vehicle plus one
// step at the lane's limit before the end).
InductionLoop make_induction_loop(const Network& net, const std::string& lane_id, double pos_m, double step_length_s,
                                  const std::string& where);

LoopReading read_induction_loop(const World& w, const InductionLoop& loop);

}  // namespace fastsim
