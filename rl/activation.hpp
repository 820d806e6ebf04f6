// Activation zones on lanes: where AVs are driven by the policy. Precomputed per lane from the
// scenario's zones (edge + interval); a junction-internal lane belongs to a zone when the zone covers
// the end of the lane leading into it or the start of the lane it leads to.
#pragma once
#include <vector>

#include "sim/net/network.hpp"
#include "rl/rl_scenario.hpp"

namespace fastsim::rl {

struct ActivationMap {
  std::vector<double> from_m, to_m;  // per lane; from > to means "never"
  bool active(int lane, double pos_m) const { return pos_m >= from_m[lane] && pos_m <= to_m[lane]; }
};

ActivationMap build_activation_map(const Network& net, const RlScenario& sc);

}  // namespace fastsim::rl
