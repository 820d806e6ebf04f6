// A validation case with a trained policy driving the activated AVs (issue 21): the environment settings
// both sides take from the policy's run description, so that fastsim and SUMO run the same controller.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "rl/env_config.hpp"
#include "rl/ppo/loaded_policy.hpp"
#include "validation/case.hpp"

namespace fastsim::validation {

// The policy's observation range, speed actions, lane-change request duration and decision interval,
// with the case's duration, step length and car-following model. Throws InputError unless the policy
// decides once per simulation step (both sides act between two steps).
rl::EnvConfig policy_env_config(const rl::LoadedPolicy& policy, const CaseSpec& c);

// The state tensors of a case's first decisions, as one side built them, written as JSON for comparing
// the two sides (tests/cli/policy_in_sumo.sh).
class TensorTrace {
 public:
  explicit TensorTrace(int max_decisions) : max_(max_decisions) {}
  void add(double time_s, const rl::ObsView& o, int C, int N);
  void write(const std::string& path) const;  // atomic; nothing when no decision was traced
 private:
  int max_;
  nlohmann::json steps_ = nlohmann::json::array();
};

// Adds one decision per activated slot (actions[N], -1 for empty slots) to counts.
void count_decisions(const int32_t* actions, int n, std::array<long long, 6>& counts);

}  // namespace fastsim::validation
