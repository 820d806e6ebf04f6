// LC2013's negotiation around an urgent lane change (MSLCM_LC2013::informLeader / informFollower):
// the changer that is blocked decides whether to overtake the target-lane leader or fall in behind it,
// and whether the target-lane follower should brake to let it in or pass it. The outcome is speed
// advice (applied in the next step's plan, weighted by lcCooperative) and, for a follower that blocks,
// a mark that lets it change away cooperatively in the same lane-change pass.
#pragma once
#include "sim/step/neighbours.hpp"
#include "sim/step/world.hpp"

namespace fastsim {

// LC2013 constants shared by the negotiation and the motivations.
constexpr double kHelpOvertake_mps = 10.0 / 3.6;    // HELP_OVERTAKE
constexpr double kCongestedSpeed_mps = 60.0 / 3.6;  // MSVehicle::congested(); no overtaking on the right above
constexpr double kPositionEps_m = 0.1;              // POSITION_EPS

struct UrgentChange {
  int dir = 0;                // -1 right, +1 left
  double left_space_m = 0.0;  // from the front to the end of the current lane's continuation
  int lanes_to_cross = 1;
  Neighbour lead, follow;  // on the target lane, bumper gaps
  bool blocked_by_lead = false, blocked_by_follow = false;
};

// The changer i could not change now (at least one of the two is blocking).
void ask_for_help(World& w, int i, const UrgentChange& c);

// Speed advice for vehicle j's next step. As in SUMO's patchSpeed an advice below what j reaches by
// braking normally is ignored; several advices give their minimum.
void advise_speed(World& w, int j, double v_mps);

}  // namespace fastsim
