// The ALINEA options shared by fastsim-eval, fastsim-run and validate-against-sumo (the defaults are the
// lane drop's sweep, docs/alinea.md).
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "control/alinea.hpp"
#include "examples/cli_common.hpp"

namespace fastsim {

struct AlineaOptions {
  control::AlineaParams params;
  std::string detector_edge;     // empty: the map's
  double detector_pos_m = -1.0;  // < 0: the map's
};

inline void add_alinea_options(CLI::App& app, AlineaOptions& o) {
  control::AlineaParams& p = o.params;
  app.add_option("--alinea-gain", p.gain_vph, "ALINEA gain K_R, veh/h per occupancy point")
      ->check(number_within(0, 1e5))
      ->capture_default_str();
  app.add_option("--alinea-target", p.target_occupancy_pct, "ALINEA target occupancy downstream, %")
      ->check(number_within(0.1, 99))
      ->capture_default_str();
  app.add_option("--alinea-green", p.green_s, "Green per cycle, s")->check(number_within(0.1, 600))->capture_default_str();
  app.add_option("--alinea-yellow", p.yellow_s, "Yellow after each green, s")
      ->check(number_within(0, 600))
      ->capture_default_str();
  app.add_option("--alinea-per-green", p.released_per_green,
                 "Vehicles one green releases (turns the rate into the cycle length)")
      ->check(number_within(0.1, 1000))
      ->capture_default_str();
  app.add_option("--alinea-min-cycle", p.min_cycle_s, "Shortest cycle, s (bounds the rate from above)")
      ->check(number_within(0.1, 600))
      ->capture_default_str();
  app.add_option("--alinea-max-cycle", p.max_cycle_s, "Longest cycle, s (bounds the rate from below)")
      ->check(number_within(0.1, 600))
      ->capture_default_str();
  app.add_option("--alinea-initial-rate", p.initial_rate_vph,
                 "Metering rate of the first cycle, veh/h (with --alinea-gain 0: a fixed-rate meter)")
      ->check(number_within(1, 1e5))
      ->capture_default_str();
  app.add_option("--alinea-detector-edge", o.detector_edge,
                 "Edge whose every lane gets an ALINEA detector (default: the map's meter detector edge)");
  app.add_option("--alinea-detector-pos", o.detector_pos_m,
                 "Position of the detectors on that edge, m (default: the map's)")
      ->check(number_within(0, 1e5));
}

}  // namespace fastsim
