// LC2013's motivations to change lanes, as SUMO 1.15 evaluates them for one vehicle and direction:
// strategic (with urgency and the "stay" rules), cooperative, speed gain, keep right, and the ban on
// overtaking on the right. The lane-change phase (sim/lane_change/change_lanes.cpp) orders vehicles, checks safety
// and executes; the negotiation of a blocked urgent change is in sim/lane_change/lane_change_help.hpp.
#pragma once
#include "sim/lane_change/lane_change_help.hpp"
#include "sim/step/neighbours.hpp"
#include "sim/step/world.hpp"

namespace fastsim {

constexpr double kNeighbourLookAround_m = 200.0;  // how far leaders / followers are searched on a target lane
constexpr double kLookAheadSpeedMemory = 0.9;     // LC2013's LOOK_AHEAD_SPEED_MEMORY

enum class Reason { None, Strategic, Command, Cooperative, SpeedGain, KeepRight };

struct Want {
  int dir = 0;  // -1 right, +1 left
  Reason reason = Reason::None;
  bool urgent = false;
  double left_space_m = 0.0;  // strategic: room left on the current lane's continuation
  int lanes_to_cross = 1;
};

// LC2013's ban on overtaking on the right while not congested: behind-and-right of a slower vehicle on
// the left lane, stay behind it (speed advice, braking at most b) and build up the wish to move left.
struct OvertakeRight {
  double v_safe = kNoCap;  // the speed that stays behind the left leader
  bool push_left = false;  // it would have to brake for it soon: change left instead
};

// The neighbour lane in direction dir (-1 right, +1 left); -1 if none.
inline int lc_neighbour(const World& w, int lane, int dir) {
  return dir < 0 ? w.net.lanes[lane].right : w.net.lanes[lane].left;
}
// On the own lane the leader is the next vehicle in the lane order (or found beyond the lane end).
inline Neighbour own_lane_leader(const World& w, int i) {
  const std::vector<int>& lv = w.lane_vehicles[w.lane[i]];
  const int k = w.rank[i];
  if (k + 1 < static_cast<int>(lv.size())) {
    const int j = lv[k + 1];
    return {j, w.pos_m[j] - w.length_m[j] - w.pos_m[i]};
  }
  return leader_ahead(w, w.route[i], w.lane[i], w.pos_m[i], kNeighbourLookAround_m, i);
}
// Whether `target` keeps the route at least as well as `from` (no lane that ends or leads elsewhere).
inline bool keeps_route(const World& w, int i, int from, int target) {
  return w.routes.keeps_route(w.route[i], from, target);
}
// The strategic wish towards the route's best lane (urgent or not; dir 0 if on a best lane).
Want strategic_want(const World& w, int i);
// LC2013's strategic stay rules for a non-urgent change towards `target`.
bool strategic_stay(const World& w, int i, int dir, int target);
// Behind-and-right of a slower left-lane vehicle `lead` while not congested: stay behind it.
OvertakeRight no_overtaking_on_the_right(World& w, int i, const Neighbour& lead);
// A vehicle marked as blocking an urgent changer moves out of its way.
Want cooperative_want(const World& w, int i);
// LC2013's anticipateFollowSpeed for any number of vehicles: the speed next second behind `lead` (or on
// a free lane whose end is `dist` ahead), capped by the own lane's desired speed. The Euler safe speed
// (brake gaps, as Krauss) is written at once; when a leader accelerates it is the model's own follow
// speed from SUMO's maxSpeed1s, queued per vehicle type and integrated kFollowBatch at a time. Every
// result is in place once flush() has returned.
class AnticipationQueue {
 public:
  explicit AnticipationQueue(const World& w)
      : w_(w), follow_(w.cf.data(), w.cfg.step_length_s), dt_(w.cfg.step_length_s) {}
  // The requests that follow are vehicle i's (its type, speeds and desired speed are read once here).
  void begin(int i);
  void add(const Neighbour& lead, double dist, bool accelerating, double* out);
  void flush() { follow_.flush(); }

 private:
  const World& w_;
  FollowQueue follow_;
  const double dt_;
  const VehicleType* type_ = nullptr;
  int kind_ = 0;
  double v_max_ = 0.0, max_speed_1s_ = 0.0;
};

// Anticipated speeds on the own lane and on the neighbour lanes n[0] (right) and n[1] (left), -1 where not
// wanted, behind their leaders; the own lane's depends on a neighbour only through the accelerating flag.
// The follow speeds of all of them integrate together.
void lane_speeds(const World& w, int i, const int n[2], const Neighbour& own_lead, const Neighbour neigh_lead[2],
                 LaneSpeeds out[2]);
// The same requests queued on `q` (results in `out` once it is flushed). Returns whether the left
// direction shares the right one's own-lane speed (same accelerating flag): then out[1].this_v gets no
// request and is to be copied from out[0].this_v after the flush.
bool queue_lane_speeds(AnticipationQueue& q, const World& w, int i, const int n[2], const Neighbour& own_lead,
                       const Neighbour neigh_lead[2], LaneSpeeds out[2]);
// Speed gain and keep right towards n in direction dir given the anticipated speeds, then a pending
// non-urgent strategic change.
Want tactical_want(World& w, int i, int dir, int n, const OvertakeRight& ovr, const Neighbour& own_lead,
                   const Neighbour& neigh_lead, LaneSpeeds s, bool strategic_this_way);

}  // namespace fastsim
