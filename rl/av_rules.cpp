#include "rl/av_rules.hpp"

#include <algorithm>

#include "rl/av_merge_rule.hpp"
#include "rl/av_stagger_rule.hpp"
#include "rl/signal_yield_rule.hpp"

#include "sim/common/error.hpp"

namespace fastsim::rl {

const std::vector<std::string>& av_rule_names() {
  static const std::vector<std::string> names = {"av-hold", "av-yield", "av-merge", "av-stagger", "signal-yield"};
  return names;
}

bool is_av_rule(const std::string& name) {
  const std::vector<std::string>& n = av_rule_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

std::string av_rule_list(const std::string& last_joiner) {
  const std::vector<std::string>& n = av_rule_names();
  std::string s;
  for (size_t k = 0; k < n.size(); ++k) s += (k == 0 ? "" : k + 1 == n.size() ? " " + last_joiner + " " : ", ") + n[k];
  return s;
}

std::unique_ptr<AvRule> make_av_rule(const Map& map, const AvRuleSpec& spec) {
  if (spec.name == "av-hold") return std::make_unique<AvHoldRule>(map, spec.hold);
  if (spec.name == "av-yield") return std::make_unique<AvYieldRule>(map, spec.yield);
  if (spec.name == "av-merge") return std::make_unique<AvMergeRule>();
  if (spec.name == "av-stagger") return std::make_unique<AvStaggerRule>(map, spec.stagger);
  if (spec.name == "signal-yield") return std::make_unique<SignalYieldRule>(spec.yield);
  throw InputError("unknown AV rule '" + spec.name + "' (" + av_rule_list() + ")");
}

}  // namespace fastsim::rl
