// Capacity and capacity drop per bottleneck, in both simulators (SPEC §10's capacity mode): uniform
// arrivals at a ladder of rates, several random streams each; a run "breaks down" at a bottleneck when a
// queue stands upstream of it through several whole detector intervals. The free-flow capacity is the
// highest flow sustained by runs that did not break down (the pre-breakdown capacity: near capacity the
// merge is metastable, some streams break down and others pass), the congested discharge the mean
// detector flow over the intervals with a queue (all rates), and the drop the relative difference.
#pragma once
#include <string>
#include <vector>

#include "sim/net/scenario.hpp"
#include "validation/case.hpp"

namespace fastsim::validation {

// One run of the ladder: a map, a rate, a random stream, both simulators' results.
struct CapacityRun {
  int map = 0;
  double rate_vph = 0.0;
  const CaseResult* fastsim = nullptr;
  const CaseResult* sumo = nullptr;
};

// Per bottleneck and simulator, what the ladder showed.
struct CapacityFigures {
  std::string map, bottleneck;
  double free_flow_vph[2] = {0, 0};  // fastsim, SUMO: highest mean flow of runs without a breakdown
  double breakdown_free_rate_vph[2] = {0, 0};  // highest rate at which no run broke down (0: none)
  double discharge_vph[2] = {0, 0};  // mean detector flow over saturated intervals (0: never saturated)
  int saturated_bins[2] = {0, 0};
  double drop_pct(int sim) const;    // 100 (1 - discharge / free flow); 0 if either is missing
};

// Writes capacity.md and capacity.csv into dir; returns the figures (for stdout).
std::vector<CapacityFigures> write_capacity_report(const std::string& dir, const std::string& command,
                                                   const std::vector<Scenario>& maps,
                                                   const std::vector<CapacityRun>& runs, double step_length_s,
                                                   double duration_s, const std::string& car_follow);

}  // namespace fastsim::validation
