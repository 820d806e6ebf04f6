// validate-against-sumo's command line: its options, and what they say beyond their own checks.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "examples/alinea_options.hpp"
#include "examples/stagger_options.hpp"

namespace fastsim::validation {

constexpr double kCapacityDurationS = 900.0;  // issue 16: "passes for 900 s without a queue"

struct Options {
  std::string map = "all";
  std::vector<double> demands;
  int episodes = 10;
  double duration_s = 1200.0;
  double step_length_s = 1.0;
  std::string car_follow = "krauss";
  uint64_t seed = 1;
  int64_t sumo_seed = -1;  // -1: the same as seed
  std::string out = "validation-report";
  int jobs = 0;
  std::string maps_dir;
  bool no_plots = false;
  bool capacity = false;
  std::string controller = "nc";
  AlineaOptions alinea;
  control::StaggerParams stagger;  // controller "stagger"; its rate: alinea's (apply_stagger_defaults)
  BreakdownParams breakdown;       // the breakdown detector of both sides (breakdown.md)
  std::string checkpoint;  // controller "policy"
  double av_share = 0.0;   // without a policy: AVs that drive by the driver model (SPEC 5's study)
  bool conservative_avs = false;
  int trace_decisions = 0;
  double sigma = -1.0;
  bool trajectories = false;
  std::string worker_case;  // hidden: run one SUMO case (in a child process)
};

// What the options say beyond their own checks: the controller, and the policy's AV share (a bad policy
// file is a one-line error before any case runs).
struct Controlled {
  std::vector<std::string> controllers;  // "nc" first, then the controller compared with it
  double av_share = 0.0;
  bool conservative_avs = false;
};

// The command line, parsed into o.
void add_options(CLI::App& app, Options& o);
// The options' combinations checked (a bad policy file is a one-line error before any case runs), o's
// defaults that depend on others filled in.
Controlled check_options(const CLI::App& app, Options& o);

}  // namespace fastsim::validation
