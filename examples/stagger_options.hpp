// The staggered meter's and the breakdown detector's options, shared by fastsim-eval and fastsim-run
// (docs/lane_drop_room.md). The stagger's cycle is ALINEA's (examples/alinea_options.hpp).
#pragma once
#include <CLI/CLI.hpp>
#include <vector>

#include "control/stagger.hpp"
#include "examples/cli_common.hpp"
#include "sim/metrics/breakdown.hpp"

namespace fastsim {

inline void add_stagger_options(CLI::App& app, control::StaggerParams& p) {
  std::vector<double>& offsets = p.offsets;
  bool& pair_choice = p.pair_choice;
  double& queue_zone_m = p.queue_zone_m;
  app.add_option("--stagger-guard-speed", p.guard_speed_mps,
                 "--controller stagger: below this mean speed past the detectors, m/s, the guard's cycle (0: no guard)")
      ->check(number_within(0, 100))
      ->capture_default_str();
  app.add_option("--stagger-guard-release", p.guard_release_mps, "... until the mean speed is back above this, m/s")
      ->check(number_within(0, 100))
      ->capture_default_str();
  app.add_option("--stagger-guard-cycle", p.guard_cycle_s, "The guard's cycle, s")
      ->check(number_within(0.1, 600))
      ->capture_default_str();
  app.add_flag("--stagger-pair-choice,!--no-stagger-pair-choice", pair_choice,
               "--controller stagger: a due green goes to the zipper partner lane when it has more vehicles queued "
               "(the default)");
  app.add_flag("--stagger-spare-slots,!--no-stagger-spare-slots", p.spare_slots,
               "--controller stagger with the pair choice: a green neither the lane nor its partner has a vehicle for "
               "goes to the lane with the most vehicles queued (the default)");
  app.add_option("--stagger-queue-zone", queue_zone_m, "The queue counted for --stagger-pair-choice: the last metres before the stop line")
      ->check(number_within(1, 1e4))
      ->capture_default_str();
  app.add_option("--stagger-offsets", offsets,
                 "--controller stagger: per link of the meter light, the start of its green as a fraction of the "
                 "cycle in [0, 1) (default for 4 links: 0 0.5 0.25 0.75, lanes 0, 2, 1, 3 in turn)")
      ->delimiter(',');
}

// --controller stagger's own defaults, its measured recipe (control::stagger_recipe; docs/lane_drop_room.md:
// no breakdown in the lane drop's evaluation episodes, +9.7 / +12.3 / +10.5 points over no control from
// 2000 veh/h). Every option the user gives wins.
inline void apply_stagger_defaults(const CLI::App& app, control::AlineaParams& rate, control::StaggerParams& p) {
  const control::StaggerParams r = control::stagger_recipe();
  if (app.count("--alinea-gain") == 0) rate.gain_vph = r.rate.gain_vph;
  if (app.count("--alinea-initial-rate") == 0) rate.initial_rate_vph = r.rate.initial_rate_vph;
  if (app.count("--alinea-min-cycle") == 0) rate.min_cycle_s = r.rate.min_cycle_s;
  if (app.count("--stagger-pair-choice") == 0 && app.count("--no-stagger-pair-choice") == 0) p.pair_choice = r.pair_choice;
  if (app.count("--stagger-spare-slots") == 0 && app.count("--no-stagger-spare-slots") == 0)
    p.spare_slots = r.spare_slots && p.pair_choice;
  if (app.count("--stagger-guard-speed") == 0) p.guard_speed_mps = r.guard_speed_mps;
  if (app.count("--stagger-guard-release") == 0) p.guard_release_mps = r.guard_release_mps;
  if (app.count("--stagger-guard-cycle") == 0) p.guard_cycle_s = r.guard_cycle_s;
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
