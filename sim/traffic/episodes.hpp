// The traffic episodes of §4. An episode is addressed by (map, split, condition, index) and generated
// deterministically from the set's seed: a total inflow that varies smoothly over time around the
// condition's nominal rate, a random split of it over the routes (entries and turning rates), Poisson
// arrivals per second and route, vehicle kinds by penetration rate.
// The training set holds 5000 episodes per map, conditions mixed (episode k has the map's demand level
// k mod #levels); the evaluation set holds 20 episodes per input rate. The two use disjoint random
// streams.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/traffic/demand.hpp"
#include "sim/net/scenario.hpp"

namespace fastsim {

enum class EpisodeSplit : uint8_t { Train = 0, Eval = 1 };

const char* split_name(EpisodeSplit s);
EpisodeSplit parse_split(const std::string& s);  // "train" | "eval"; throws InputError otherwise

struct EpisodeSetConfig {
  uint64_t seed = 1;
  double duration_s = 1200.0;
  double av_share = 0.0;
  bool conservative_avs = false;
  double flow_variation = 0.3;   // the total inflow stays within nominal x [1 - v, 1 + v]
  double split_variation = 0.3;  // each route share is scaled by U[1 - v, 1 + v], then renormalised
  int flow_knots = 5;            // control points of the smooth inflow profile over the episode
  int train_size = 5000;
  int eval_size = 20;
};

struct EpisodeId {
  EpisodeSplit split = EpisodeSplit::Eval;
  double condition_vph = 0.0;  // nominal total inflow
  int index = 0;
};

// Training episode k (its condition is the map's demand level k mod #levels).
EpisodeId train_episode(const Scenario& sc, const EpisodeSetConfig& cfg, int index);
// Evaluation episode k of a condition.
EpisodeId eval_episode(const EpisodeSetConfig& cfg, double condition_vph, int index);

// The episode's trips into `out` (cleared, capacity kept), sorted by scheduled time.
void generate_episode(const Scenario& sc, const EpisodeSetConfig& cfg, const EpisodeId& id, std::vector<TripSpec>& out);

// The random stream of an episode (disjoint across splits, conditions and indices).
uint64_t episode_stream(const EpisodeId& id);

// The nominal-relative inflow multiplier of an episode at time t (for plots and tests).
double inflow_multiplier(const EpisodeSetConfig& cfg, const EpisodeId& id, double t_s);

}  // namespace fastsim
