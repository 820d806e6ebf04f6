#include "rl/av_rules.hpp"

#include "sim/common/error.hpp"

namespace fastsim::rl {

std::unique_ptr<AvRule> make_av_rule(const Map& map, const AvRuleSpec& spec) {
  if (spec.name == "av-hold") return std::make_unique<AvHoldRule>(map, spec.hold);
  if (spec.name == "av-yield") return std::make_unique<AvYieldRule>(map, spec.yield);
  throw InputError("unknown AV rule '" + spec.name + "' (av-hold or av-yield)");
}

}  // namespace fastsim::rl
