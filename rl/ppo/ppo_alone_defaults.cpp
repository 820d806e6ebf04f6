#include "rl/ppo/ppo_alone_defaults.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

namespace fastsim::rl {

namespace {

// The maps (and kinds of policy) whose measured PPO alone departs from the general defaults; every other
// map takes PpoAloneDefaults as declared. --help is written from this table.
struct MapDefaults {
  std::string map;
  bool virtual_signals;
  PpoAloneDefaults d;
};

// The general defaults but for the number of iterations.
PpoAloneDefaults for_iterations(int iterations) {
  PpoAloneDefaults d;
  d.iterations = iterations;
  return d;
}

const std::vector<MapDefaults>& measured_maps() {
  static const std::vector<MapDefaults> rows = [] {
    std::vector<MapDefaults> r;
    // Without the equity term: eta_a 1/300 pays for the long waits no control causes and hides half of
    // a hold's value (issue 40). With 3 epochs of 4 minibatches, 800 iterations: at 400 one draw of three
    // was still at no control; at 800 every draw gained 9-12 points from 2000 veh/h (docs/tuning.md,
    // 2026-12-24 / 25). One pass of 12 minibatches (as many Adam steps, each sample seen once) trains
    // 2.2x the env-steps per second; 1600 of its iterations take about the wall time of those 800.
    PpoAloneDefaults lane_drop = for_iterations(1600);
    lane_drop.eta_a = 0.0;
    lane_drop.epochs = 1;
    lane_drop.minibatches = 12;
    r.push_back({"lane_drop", false, lane_drop});
    // DVC: +5.2 to +9.7 points at 1500 / 2000 veh/h on both seeds at 3.84 M env-steps (docs/tuning.md, 2026-12-25).
    r.push_back({"three_way", false, for_iterations(1600)});
    // CVTSC-80: +8.9 to +11.0 points at 1500 / 2000 veh/h on both seeds by 960 000 env-steps.
    r.push_back({"three_way", true, for_iterations(400)});
    // DVC: +3.5 to +4.5 points at 1500 / 2000 veh/h on both seeds by 3.84 M env-steps (+1.0 to +2.2 by 1.92 M).
    r.push_back({"four_way", false, for_iterations(1600)});
    return r;
  }();
  return rows;
}

}  // namespace

PpoAloneDefaults ppo_alone_defaults(const std::string& map, bool virtual_signals) {
  for (const MapDefaults& row : measured_maps())
    if (row.map == map && row.virtual_signals == virtual_signals) return row.d;
  return PpoAloneDefaults{};
}

std::string ppo_alone_defaults_help() {
  const PpoAloneDefaults general;
  std::ostringstream out;
  for (const MapDefaults& row : measured_maps()) {
    out << row.map << (row.virtual_signals ? " with --controller cvtsc " : " ") << row.d.iterations;
    std::string with;
    if (row.d.eta_a) {
      std::ostringstream eta_a;
      eta_a << *row.d.eta_a;
      with += " --eta-a " + eta_a.str();
    }
    if (row.d.epochs != general.epochs) with += " --epochs " + std::to_string(row.d.epochs);
    if (row.d.minibatches != general.minibatches) with += " --minibatches " + std::to_string(row.d.minibatches);
    if (!with.empty()) out << " with" << with;
    out << "; ";
  }
  out << "any other map " << general.iterations;
  return out.str();
}

void apply_ppo_alone_defaults(TrainConfig& c, const std::function<bool(const std::string&)>& given) {
  if (c.teacher.total() > 0) return;
  const PpoAloneDefaults d = ppo_alone_defaults(c.map, c.env.virtual_signals);
  if (!given("--init-full-speed-prob")) c.init_full_speed_prob = d.init_full_speed_prob;
  if (!given("--persist")) c.ppo.persist = d.persist;
  if (!given("--teacher-select-episodes")) c.teacher.select_episodes = d.select_episodes;
  if (!given("--iterations")) c.iterations = d.iterations;
  if (d.eta_a && !given("--eta-a")) c.env.eta_a = *d.eta_a;
  if (!given("--epochs")) c.epochs = d.epochs;
  // A batch smaller than the default's minibatches (a tiny test run) takes one sample per minibatch.
  if (!given("--minibatches")) c.minibatches = std::min(d.minibatches, c.envs * c.steps);
}

}  // namespace fastsim::rl
