// The staggered meter made of AVs (issue 46): the guarded staggered meter's schedule (control/stagger.hpp,
// --controller stagger's recipe) run as a virtual signal for the activated AVs on the edge after the
// meter light (the lane drop's edge 3, before the 4->2 zipper). An AV on that edge stops until its lane's
// virtual green (with the pair choice and the spare slots on the vehicles queued in each lane), then
// drives on at full speed with the humans behind it; the next AV of the lane waits for a later green. So
// the merges receive AV-led platoons a slot apart instead of whatever arrives, and the guard (below 14 m/s
// past the meter's detectors, the cycle made 10 / 7 as long) slows the releases when the 2-lane section
// slows. The cycle is that of `rate_vph` (AvStaggerParams) instead of the meter's 7 s.
// The rule reads the whole edge and the guard's detectors, which no AV sees: a teacher with more
// information than its student, like av-hold without --hold-seen.
#pragma once
#include <cstdint>
#include <vector>

#include "control/stagger.hpp"
#include "control/stagger_meter.hpp"
#include "rl/av_rule.hpp"
#include "rl/env.hpp"

namespace fastsim::rl {

struct AvStaggerParams {
  // The virtual meter's rate in released AVs, veh/h: each green lets one AV go with the humans behind it,
  // so the rate must be that of the meter (2057 veh/h) over the platoon (about 1 / AV share).
  double rate_vph = 600.0;
};

class AvStaggerRule : public AvRule {
 public:
  // Throws InputError when the map has no meter light or the rate is not within (0, 10^4] veh/h.
  AvStaggerRule(const Map& map, const AvStaggerParams& p);
  void reset() override;
  void act(const Env& env, int32_t* actions) override;
  const std::string& virtual_state() const { return ctl_.state(); }  // per lane of the hold edge: G, y or r

  static constexpr double kQueuedMps = 2.0;  // a vehicle slower than this counts as queued for the pair choice

 private:
  const Map& map_;
  control::StaggerSite site_;
  control::StaggerController ctl_;
  bool started_ = false;
  std::vector<int> lane_link_;     // per lane index: the light's link whose target it is, -1: none
  std::vector<uint8_t> released_;  // per world slot: the AV there has had its green on the hold edge
};

}  // namespace fastsim::rl
