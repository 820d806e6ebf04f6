// Generalised advantage estimation over a rollout and the normalisation of the advantages, as free
// functions on the rollout's columns (index i = t * B + b: step t of environment b), so that they can
// be tested on hand values.
#pragma once
#include <cstdint>
#include <vector>

namespace fastsim::rl {

struct RolloutColumns {
  int B = 0, T = 0;                       // environments, steps per environment
  const std::vector<double>* reward = nullptr;
  const std::vector<double>* value = nullptr;        // V(s_t), in return units
  const std::vector<uint8_t>* truncated = nullptr;   // the episode hit its time limit after step t
  const std::vector<double>* final_value = nullptr;  // V of the state the truncated episode ended in
  const std::vector<double>* bootstrap = nullptr;    // [B] V of the state after the rollout's last step
};

// GAE(gamma, lambda) per environment, backwards in time. A truncation is not a terminal state: its
// step bootstraps from the value of the state its episode ended in, and the advantage does not flow
// across into the next episode. Returns are advantage + value.
void compute_gae(const RolloutColumns& r, double gamma, double lambda, std::vector<double>& advantage,
                 std::vector<double>& returns);

// Advantages of the decisions with at least one activated AV (num_avs > 0) shifted to mean 0 and scaled
// to std 1 over those decisions only; the others are left as they are (they carry no policy loss).
void normalize_advantages(std::vector<double>& advantage, const std::vector<int>& num_avs);

// How much of the returns' variance the values explained: 1 - Var(return - value) / Var(return) (1: all,
// 0: no better than the mean); 0 when the returns do not vary.
double explained_variance(const std::vector<double>& returns, const std::vector<double>& values);

}  // namespace fastsim::rl
