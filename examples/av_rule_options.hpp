// The hand-written AV rules' options, shared by fastsim-eval (--controller av-hold / av-yield) and
// fastsim-train (--teacher av-hold / av-yield); the hold rule's defaults are the lane drop's, the yield
// rule's the intersections' (docs/tuning.md).
#pragma once
#include <CLI/CLI.hpp>

#include "examples/cli_common.hpp"
#include "rl/av_rules.hpp"

namespace fastsim {

inline void add_av_rule_options(CLI::App& app, rl::AvRuleSpec& rule) {
  rl::AvHoldParams& hold = rule.hold;
  rl::AvYieldParams& yield = rule.yield;
  app.add_option("--hold-edge", hold.hold_edge, "av-hold: the edge whose activated AVs hold")->capture_default_str();
  app.add_option("--hold-density-edge", hold.density_edge, "av-hold: the edge whose density switches the rule")
      ->capture_default_str();
  app.add_option("--hold-on", hold.on,
                 "av-hold: the AVs hold once the density edge is this much covered by vehicles at 7.5 m each")
      ->check(number_within(0, 1))
      ->capture_default_str();
  app.add_option("--hold-off", hold.off, "av-hold: ... and drive on once it is below this")
      ->check(number_within(0, 1))
      ->capture_default_str();
  app.add_flag("--hold-seen", hold.seen,
               "av-hold: each AV judges the density of the part of the density edge it observes ahead (and holds "
               "only if it sees 30 m of it), as a policy must, instead of the whole edge");
  app.add_flag("--hold-follow", hold.follow,
               "av-hold with --hold-seen: an AV that sees an activated AV holding ahead on the hold edge holds too");
  app.add_option("--av-stagger-rate", rule.stagger.rate_vph,
                 "av-stagger: the virtual meter's rate in released AVs (each leads the humans behind it), veh/h")
      ->check(number_within(1, 1e4))
      ->capture_default_str();
  app.add_option("--yield-within", yield.within_m, "av-yield: only AVs at most this far from their stop line yield, m")
      ->check(number_within(0.1, 1e4))
      ->capture_default_str();
  app.add_option("--yield-max-hold", yield.max_hold_s,
                 "av-yield: an AV yields at most this long, then drives on without yielding again, s")
      ->check(number_within(0.1, 1e4))
      ->capture_default_str();
  app.add_option("--yield-waiting", yield.waiting_s,
                 "av-yield: a vehicle counts as waiting for the AV's stream after standing this long, s")
      ->check(number_within(0, 1e4))
      ->capture_default_str();
}

}  // namespace fastsim
