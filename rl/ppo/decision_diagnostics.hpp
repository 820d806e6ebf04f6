// What the AVs did where, and what the advantage estimator said of it: per edge of the map, the share of
// each action among the activated AVs' decisions and the mean (normalised) advantage of the decisions
// that stopped (speed 0) against those that drove on (full speed), with standard errors. With a
// reference rule (a teacher that only labels), the same split for the states where the rule would stop:
// does the estimator favour the hold where the rule holds? One row per edge and iteration,
// diagnostics.csv beside train.csv.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/net/network.hpp"

namespace fastsim::rl {

extern const char* const kDiagnosticsCsvHeader;

// The rollout's decisions, [n samples x N slots] each; edge -1 = empty slot. rule_stop (may be null):
// 1 where the reference rule would stop that AV, 0 where not. adv[n]: each sample's advantage, shared by
// its AVs (the standard errors treat decisions as independent, so they understate the noise of AVs that
// share a sample).
struct RolloutDecisions {
  int n = 0, N = 0;
  const int32_t* actions = nullptr;
  const int32_t* edges = nullptr;
  const int8_t* rule_stop = nullptr;
  const double* adv = nullptr;
};

// CSV rows (without header) for one iteration, edges in network order.
std::vector<std::string> diagnostic_rows(int iteration, long long env_steps, const Network& net,
                                         const RolloutDecisions& d);

}  // namespace fastsim::rl
