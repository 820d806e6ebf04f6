// The breakdowns of validate-against-sumo's conditions in both simulators (breakdown.md, breakdown.csv and
// stdout): per map, controller and rate, the share of episodes in which a bottleneck broke down, their
// mean onset and which bottleneck broke down first, by the same rule (sim/metrics/breakdown.hpp) read
// from each simulator's own vehicles.
#pragma once
#include <string>
#include <vector>

#include "validation/case.hpp"

namespace fastsim::validation {

// One map, controller and rate: each episode's first breakdown in each simulator.
struct BreakdownCondition {
  std::string map;
  std::string controller;  // "nc", "alinea", "stagger" or "policy"
  double demand_vph = 0.0;
  std::vector<std::string> bottlenecks;      // the map's names, by index
  std::vector<CaseBreakdown> fastsim, sumo;  // per episode
};

// One simulator's episodes of a condition.
struct BreakdownShare {
  int episodes = 0;
  int broke_down = 0;
  double pct = 0.0;            // broke_down / episodes
  double mean_onset_s = -1.0;  // over the episodes that broke down, -1: none did
  std::vector<int> first;      // per bottleneck: the episodes in which it broke down first
};
BreakdownShare breakdown_share(const std::vector<CaseBreakdown>& episodes, int bottlenecks);

void write_breakdown_table(const std::string& dir, const std::string& command, const BreakdownParams& p,
                           const std::vector<BreakdownCondition>& conditions);

}  // namespace fastsim::validation
