// The per-group figures of SPEC 8 (route group x HV/AV: released vehicles, throughput, travel-time
// quartiles) as JSON, the same in fastsim-run and fastsim-eval.
#pragma once
#include <nlohmann/json.hpp>

#include "sim/metrics/metrics.hpp"

namespace fastsim {

inline nlohmann::json groups_json(const Metrics& m) {
  nlohmann::json groups = nlohmann::json::object();
  for (const auto& [g, q] : m.travel_time_by_group_s)
    groups[g] = {{"released", q.count},
                 {"throughput_pct", m.throughput_by_group_pct.at(g)},
                 {"travel_time_median_s", q.median},
                 {"travel_time_q25_s", q.q25},
                 {"travel_time_q75_s", q.q75}};
  for (const auto& [g, t] : m.throughput_by_group_pct)
    if (!groups.contains(g)) groups[g] = {{"released", 0}, {"throughput_pct", t}};
  return groups;
}

}  // namespace fastsim
