// One simulation step = the phases of sim/step/phases.hpp in SUMO's order, then the clock advances.
#pragma once
#include "sim/step/world.hpp"

namespace fastsim {

void step(World& w);

// The end of a step: the step count and the clock advance (step() calls it after the phases).
void advance_clock(World& w);

// Steps until the clock reaches `until_s`.
void run_until(World& w, double until_s);

}  // namespace fastsim
