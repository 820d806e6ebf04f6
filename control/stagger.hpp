// A staggered meter's phase, simulator-agnostic like control/alinea.hpp: every link of the meter light
// (one per lane at the lane drop's node 3) shows its own short green once per cycle, at its own offset
// within the cycle, so the lanes release one vehicle each at different times instead of four abreast.
//
// Why: four vehicles released abreast reach the 4->2 zipper together, pair up, and the two pairs reach
// the 2->1 zipper together; a merge that has to interleave two vehicles arriving at once brakes one of
// them, and under Krauss dawdling that braking is what grows into the breakdown (docs/lane_drop_room.md).
// With offsets 0, 1/2, 1/4, 3/4 for lanes 0..3 (lanes 0 and 1 merge, so do 2 and 3; then the two pairs)
// each zipper receives its two lanes' vehicles half a cycle apart, and the last merge a vehicle every
// quarter cycle: a uniform stream at the metering rate.
//
// The cycle is given each step (a fixed one, or ALINEA's: control/stagger_meter.hpp); the phase
// advances by dt / cycle, so a changed cycle stretches the offsets without a jump.
#pragma once
#include <vector>

#include "control/alinea.hpp"

namespace fastsim::control {

class Stagger {
 public:
  // offsets: per link, the start of its green as a fraction of the cycle, in [0, 1).
  // Throws std::invalid_argument on an empty list, an offset outside [0, 1), green <= 0 or yellow < 0.
  Stagger(std::vector<double> offsets, double green_s, double yellow_s);
  void reset() { phase_ = 0.0; }
  int links() const { return static_cast<int>(offsets_.size()); }
  // What link `link` shows during the step about to run, when the cycle is `cycle_s`.
  MeterLight light(int link, double cycle_s) const;
  // After a step of `dt_s` run under a cycle of `cycle_s`.
  void advance(double dt_s, double cycle_s);
  double phase() const { return phase_; }

 private:
  std::vector<double> offsets_;
  double green_s_, yellow_s_;
  double phase_ = 0.0;  // position in the cycle, [0, 1)
};

// The lane drop's default: lanes 0, 2, 1, 3 in turn, a quarter cycle apart.
std::vector<double> default_stagger_offsets(int links);

}  // namespace fastsim::control
