// A hand-written AV controller, no learning: how much room the AVs' own actions leave at a bottleneck.
// The activated AVs on one edge stop (speed action 0) while the road downstream is dense, and drive at
// full speed otherwise; density = the share of a downstream edge's lanes covered by vehicles at 7.5 m
// each, with hysteresis (on above `on`, off below `off`). With the AVs upstream of the lane drop's first
// merge holding while the 2-lane section fills, it is a crude inflow meter made of AVs.
// `seen`: each AV decides on what it observes, as a policy must: the density of the part of the density
// edge within its observation range ahead (only AVs that see at least kMinSeen_m of it hold), with the
// AV's own standstill as the hysteresis state (a stopped AV drives on below `off`, a moving one stops
// above `on`). The global form judges the whole edge, which no AV sees: imitating it gives a policy
// that holds on its own queue (docs/tuning.md).
#pragma once
#include <cstdint>
#include <string>

#include "rl/av_rule.hpp"
#include "rl/env.hpp"

namespace fastsim::rl {

struct AvHoldParams {
  std::string hold_edge = "3";     // the AVs that hold: activated AVs on this edge
  std::string density_edge = "4";  // the edge whose density switches the rule
  double on = 0.2, off = 0.14;     // density share thresholds, off <= on
  bool seen = false;               // per AV, on what it observes (above)
  bool follow = false;             // seen: an AV that sees an activated AV holding ahead on the edge holds too
};

class AvHoldRule : public AvRule {
 public:
  // Throws InputError naming the option if an edge is unknown or the thresholds are not 0 <= off <= on <= 1.
  AvHoldRule(const Map& map, const AvHoldParams& p);
  void reset() override { holding_ = false; }
  void act(const Env& env, int32_t* actions) override;
  bool holding() const { return holding_; }
  static constexpr double kMinSeen_m = 30.0;  // shorter views of the density edge are too noisy to judge

 private:
  const Map& map_;
  AvHoldParams p_;
  int hold_edge_ = -1, density_edge_ = -1;
  void act_on_what_is_seen(const Env& env, int32_t* actions) const;
  double density_length_m_ = 0.0;  // summed over the density edge's lanes
  bool holding_ = false;
};

}  // namespace fastsim::rl
