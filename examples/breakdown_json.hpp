// The breakdown figures of an evaluation (sim/metrics/breakdown.hpp): how many episodes broke down and
// when, and the outflow of those that never did (the breakdown-free capacity under that inflow pattern,
// docs/lane_drop_room.md), as JSON and as the table's columns.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "rl/ppo/evaluate.hpp"
#include "sim/net/scenario.hpp"

namespace fastsim {

struct BreakdownSummary {
  int episodes = 0, broke_down = 0;
  double fraction = 0.0;
  double mean_onset_s = -1.0;       // over the episodes that broke down, -1: none did
  double free_outflow_vph = -1.0;   // mean outflow of the episodes that never broke down, -1: none
  double broken_outflow_vph = -1.0; // mean outflow of those that did, -1: none
};

inline BreakdownSummary summarize_breakdowns(const std::vector<rl::EpisodeBreakdown>& eps) {
  BreakdownSummary s;
  s.episodes = static_cast<int>(eps.size());
  double onset = 0.0, free_out = 0.0, broken_out = 0.0;
  for (const rl::EpisodeBreakdown& e : eps)
    if (e.onset_s >= 0.0) {
      ++s.broke_down;
      onset += e.onset_s;
      broken_out += e.outflow_vph;
    } else {
      free_out += e.outflow_vph;
    }
  const int free = s.episodes - s.broke_down;
  if (s.episodes > 0) s.fraction = static_cast<double>(s.broke_down) / s.episodes;
  if (s.broke_down > 0) {
    s.mean_onset_s = onset / s.broke_down;
    s.broken_outflow_vph = broken_out / s.broke_down;
  }
  if (free > 0) s.free_outflow_vph = free_out / free;
  return s;
}

inline nlohmann::json breakdown_json(const std::vector<rl::EpisodeBreakdown>& eps, const Scenario& sc,
                                     const BreakdownParams& p) {
  const BreakdownSummary s = summarize_breakdowns(eps);
  auto or_null = [](double v) { return v < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json per = nlohmann::json::array();
  for (const rl::EpisodeBreakdown& e : eps)
    per.push_back({{"onset_s", or_null(e.onset_s)},
                   {"bottleneck", e.bottleneck < 0 ? nlohmann::json(nullptr) : nlohmann::json(sc.bottlenecks[e.bottleneck].name)},
                   {"outflow_vph", e.outflow_vph}});
  return {{"definition",
           {{"zone_m", p.zone_m}, {"speed_mps", p.speed_mps}, {"min_duration_s", p.min_duration_s}}},
          {"fraction", s.fraction},
          {"mean_onset_s", or_null(s.mean_onset_s)},
          {"breakdown_free_outflow_vph", or_null(s.free_outflow_vph)},
          {"broken_outflow_vph", or_null(s.broken_outflow_vph)},
          {"episodes", per}};
}

}  // namespace fastsim
