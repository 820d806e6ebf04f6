// The staggered meter's and the breakdown detector's options, shared by fastsim-eval and fastsim-run
// (docs/lane_drop_room.md). The stagger's cycle is ALINEA's (examples/alinea_options.hpp).
#pragma once
#include <CLI/CLI.hpp>
#include <vector>

#include "examples/cli_common.hpp"
#include "sim/metrics/breakdown.hpp"

namespace fastsim {

inline void add_stagger_options(CLI::App& app, std::vector<double>& offsets) {
  app.add_option("--stagger-offsets", offsets,
                 "--controller stagger: per link of the meter light, the start of its green as a fraction of the "
                 "cycle in [0, 1) (default for 4 links: 0 0.5 0.25 0.75, lanes 0, 2, 1, 3 in turn)")
      ->delimiter(',');
}

inline void add_breakdown_options(CLI::App& app, BreakdownParams& p) {
  app.add_option("--breakdown-zone", p.zone_m, "Breakdown detector: the last metres of each bottleneck's queue edge")
      ->check(number_within(1, 1e5))
      ->capture_default_str();
  app.add_option("--breakdown-speed", p.speed_mps, "Breakdown detector: the zone's mean speed below this, m/s ...")
      ->check(number_within(0.1, 100))
      ->capture_default_str();
  app.add_option("--breakdown-duration", p.min_duration_s, "... for at least this long, s")
      ->check(number_within(1, 1e5))
      ->capture_default_str();
}

}  // namespace fastsim
