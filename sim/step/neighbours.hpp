// Leader and follower look-up on a lane and across lane ends (along a route ahead, along incoming
// lanes behind). Gaps are bumper gaps: leader back minus own front.
#pragma once
#include <limits>

#include "sim/step/world.hpp"

namespace fastsim {

struct Neighbour {
  int slot = -1;
  double gap_m = std::numeric_limits<double>::infinity();
};

// The first vehicle whose front is ahead of `front_pos` on `lane`, continuing along `route` beyond the
// lane end for at most max_dist_m. `exclude` is never returned (the asking vehicle itself).
Neighbour leader_ahead(const World& w, int route, int lane, double front_pos, double max_dist_m, int exclude);

// The nearest vehicle whose front is at or behind `front_pos` on `lane`, continuing backwards over
// incoming lanes for at most max_dist_m; the gap is from its front to `back_pos`.
Neighbour follower_behind(const World& w, int lane, double front_pos, double back_pos, double max_dist_m, int exclude);

}  // namespace fastsim
