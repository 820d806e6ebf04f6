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
  std::vector<double> fastsim_outflow_vph, sumo_outflow_vph;  // per episode: exits per hour after the warm-up
};

// One simulator's episodes of a condition.
struct BreakdownShare {
  int episodes = 0;
  int broke_down = 0;
  double pct = 0.0;            // broke_down / episodes
  double mean_onset_s = -1.0;  // over the episodes that broke down, -1: none did
  std::vector<int> first;      // per bottleneck: the episodes in which it broke down first
  // The mean outflow of the episodes that never broke down (-1: every one did, or no outflows given):
  // above the merges' capacity, the breakdown-free capacity under the condition's inflow pattern.
  double free_outflow_vph = -1.0;
};
// outflow_vph: per episode, as many as `episodes`, or empty.
BreakdownShare breakdown_share(const std::vector<CaseBreakdown>& episodes, int bottlenecks,
                               const std::vector<double>& outflow_vph = {});


void write_breakdown_table(const std::string& dir, const std::string& command, const BreakdownParams& p,
                           const std::vector<BreakdownCondition>& conditions);

}  // namespace fastsim::validation
