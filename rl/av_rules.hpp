// Which hand-written AV rule drives (or teaches), with the parameters of each, and its construction.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "rl/av_hold_rule.hpp"
#include "rl/av_rule.hpp"
#include "rl/av_stagger_rule.hpp"
#include "rl/av_yield_rule.hpp"

namespace fastsim::rl {

// Every rule make_av_rule builds: the AV rules, then the virtual signals' (signal-yield).
const std::vector<std::string>& av_rule_names();
bool is_av_rule(const std::string& name);
std::string av_rule_list(const std::string& last_joiner = "or");  // "av-hold, av-yield, ... or signal-yield"

struct AvRuleSpec {
  std::string name;  // one of av_rule_names(); empty: none
  AvHoldParams hold;
  AvYieldParams yield;
  AvStaggerParams stagger;
};

// Throws InputError for an unknown name or parameters the map does not fit (an edge it lacks).
std::unique_ptr<AvRule> make_av_rule(const Map& map, const AvRuleSpec& spec);

}  // namespace fastsim::rl
