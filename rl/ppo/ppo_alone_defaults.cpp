#include "rl/ppo/ppo_alone_defaults.hpp"

#include <algorithm>

namespace fastsim::rl {

PpoAloneDefaults ppo_alone_defaults(const std::string& map, bool virtual_signals) {
  PpoAloneDefaults d;
  if (map == "lane_drop" && !virtual_signals) {
    // Without the equity term: eta_a 1/300 pays for the long waits no control causes and hides half of
    // a hold's value (issue 40). With 3 epochs of 4 minibatches, 800 iterations: at 400 one draw of three
    // was still at no control; at 800 every draw gained 9-12 points from 2000 veh/h (docs/tuning.md,
    // 2026-12-24 / 25). One pass of 12 minibatches (as many Adam steps, each sample seen once) trains
    // 2.2x the env-steps per second; 1600 of its iterations take about the wall time of those 800.
    d.eta_a = 0.0;
    d.iterations = 1600;
    d.epochs = 1;
    d.minibatches = 12;
  } else if (map == "three_way" && virtual_signals) {
    d.iterations = 400;  // CVTSC-80: +10 to +13 points at 1500 / 2000 veh/h on both seeds by 960 000 env-steps
  } else if (map == "three_way") {
    d.iterations = 1600;  // DVC: seed 21320071 reached +4.5 / +6.3 at 3.84 M env-steps (+2.0 / +3.8 at 1.92 M)
  }
  return d;
}

std::string ppo_alone_defaults_help() {
  return "lane_drop 1600 with --eta-a 0 --epochs 1 --minibatches 12; three_way 1600 (with --controller cvtsc "
         "400); any other map 800";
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
