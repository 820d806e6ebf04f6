// The AV hold rule's options, shared by fastsim-eval (--controller av-hold) and fastsim-train
// (--teacher av-hold); the defaults are the lane drop's (docs/tuning.md).
#pragma once
#include <CLI/CLI.hpp>

#include "examples/cli_common.hpp"
#include "rl/av_hold_rule.hpp"

namespace fastsim {

inline void add_av_hold_options(CLI::App& app, rl::AvHoldParams& hold) {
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
}

}  // namespace fastsim
