// The step as a fixed sequence of named phases.
#include "sim/step/step.hpp"

#include "sim/step/phases.hpp"

namespace fastsim {

void step(World& w) {
  for (const StepPhase& phase : kStepPhases) phase.run(w);
  advance_clock(w);
}

void advance_clock(World& w) {
  ++w.step_index;
  // Time from the step count, so that 0.1 s steps do not accumulate rounding.
  w.time_s = static_cast<double>(w.step_index) * w.cfg.step_length_s;
}

void run_until(World& w, double until_s) {
  while (w.time_s < until_s - 1e-9) step(w);
}

}  // namespace fastsim
