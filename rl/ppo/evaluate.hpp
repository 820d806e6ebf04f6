// Evaluation on the fixed evaluation episodes of a condition: every episode runs to its end with a
// controller (no control, or a trained policy acting greedily or sampling on the activated AVs); the
// metrics of §8 over all episodes, and which actions the policy took.
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "control/alinea.hpp"
#include "control/stagger_meter.hpp"
#include "rl/av_rules.hpp"
#include "sim/metrics/breakdown.hpp"
#include "rl/env.hpp"
#include "rl/env_config.hpp"
#include "rl/nn/actor_critic.hpp"
#include "sim/io/replay_recorder.hpp"
#include "sim/metrics/metrics.hpp"
#include "sim/net/route_table.hpp"

namespace fastsim::rl {

struct PolicyRef {
  const nn::ActorCritic<float>* model = nullptr;  // nullptr: no control (NC)
  const float* params = nullptr;
  bool sample = false;  // false: the most probable action (greedy); true: sampled with the episode's own RNG
};

// ALINEA metering the map's meter light during evaluation (the AVs then drive uncontrolled, unless a
// policy is given too).
struct MeterRef {
  const control::AlineaParams* params = nullptr;  // nullptr: no meter
  std::string detector_edge;                      // empty: the map's
  double detector_pos_m = -1.0;                   // < 0: the map's detector position
  // Not null: the lanes' greens staggered (control/stagger_meter.hpp) at the cycle of its own rate
  // parameters (`params` is then ignored).
  const control::StaggerParams* stagger = nullptr;
};

// Whether and when an episode's bottlenecks broke down (sim/metrics/breakdown.hpp), and its outflow.
struct EpisodeBreakdown {
  double onset_s = -1.0;  // the first breakdown of any bottleneck, -1: none
  int bottleneck = -1;    // which (Scenario::bottlenecks), -1: none
  double outflow_vph = 0.0;  // exits per hour after the warm-up, this episode
};

// Trajectories of one episode as SUMO FCD (AVs by their vType), written while it is evaluated, and/or
// recorded for a replay (rl/replay_tags.hpp: activated AVs by their actions) at every decision.
struct FcdRequest {
  std::string path;  // empty: none
  int episode = 0;   // which of the evaluated episodes
  ReplayRecorder* replay = nullptr;  // not owned; nullptr: none
};

struct Evaluation {
  Metrics metrics;
  std::array<long long, kActions> action_counts{};  // decisions of activated AVs per action
  long long decisions() const;                      // their sum
  // The same per edge the deciding AV was on (an activation zone is a stretch of one edge; junction
  // lanes are edges of their own, e.g. ":4_0").
  std::map<std::string, std::array<long long, kActions>> action_counts_by_edge;
  std::vector<EpisodeBreakdown> breakdowns;  // per episode, in order
};

// rule: a hand-written AV rule (rl/av_rules.hpp) drives the activated AVs instead of a policy (policy.model null).
// split Train: the first `episodes` training episodes of this input rate (one of the map's levels)
// instead of the evaluation episodes, for choosing a controller's parameters without touching those.
Evaluation evaluate(const RlMap& map, const RouteTable& routes, const EnvConfig& cfg, double demand_vph, int episodes,
                    const PolicyRef& policy, const MeterRef& meter = {}, const AvRuleSpec* rule = nullptr,
                    EpisodeSplit split = EpisodeSplit::Eval, const FcdRequest& fcd = {},
                    const BreakdownParams& breakdown = {});

// Throws InputError unless a policy's model reads the env's features and gives its actions (a checkpoint
// with a valid checksum may still come from another program or have been crafted).
void check_policy_fits_env(const nn::ModelConfig& model, const std::string& path);

// One episode without control (no AV activated): what doing nothing achieves on it, the reference of
// the trainer's collapse guard.
EpisodeSummary run_uncontrolled(const RlMap& map, const RouteTable& routes, const EnvConfig& cfg, const EpisodeId& id);

}  // namespace fastsim::rl
