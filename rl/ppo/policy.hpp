// Acting with the actor-critic on one environment state: logits for the activated AVs, an action per
// slot (sampled with the env's own RNG, or greedy), the joint log-probability and the value.
#pragma once
#include <cstdint>

#include "rl/env_config.hpp"
#include "rl/nn/actor_critic.hpp"
#include "rl/nn/categorical.hpp"
#include "rl/nn/ppo_loss.hpp"
#include "rl/observation.hpp"
#include "sim/common/rng.hpp"

namespace fastsim::rl {

struct Decision {
  double logp = 0.0;
  double value = 0.0;
  int num_avs = 0;
};

// actions[N] is written: -1 for slots without an activated AV. rng == nullptr acts greedily.
// logp_av[N], when given, receives each activated slot's log-probability of its action (0 elsewhere).
// Persistent exploration (nn::PpoCoefficients::persist; sampling only): with prev_actions[N] (-1 where
// the slot's AV did not decide in the previous step), an AV keeps its previous action with probability
// persist, and its log-probability is the mixture's (nn::persistent_log_prob).
inline Decision act(const nn::ActorCritic<float>& model, const float* params, const nn::SampleView& s,
                    nn::SampleCache<float>& cache, Rng* rng, int32_t* actions, double* logp_av = nullptr,
                    const int32_t* prev_actions = nullptr, double persist = 0.0) {
  model.forward(params, s, cache);
  for (int k = 0; k < s.N; ++k) actions[k] = -1;
  if (logp_av)
    for (int k = 0; k < s.N; ++k) logp_av[k] = 0.0;
  Decision d;
  d.value = cache.value;
  d.num_avs = static_cast<int>(cache.query_slot.size());
  float lp[kActions];
  for (int i = 0; i < d.num_avs; ++i) {
    const int slot = cache.query_slot[i];
    const float* mask = s.action_mask + slot * kActions;
    nn::masked_log_softmax(lp, cache.logits.row(i).data(), mask, kActions);
    int a = -1;
    int prev = rng && prev_actions && persist > 0.0 ? prev_actions[slot] : -1;
    if (prev >= 0 && !(mask[prev] > 0)) prev = -1;  // the previous action is not allowed here: decide anew
    if (prev >= 0 && rng->uniform() < persist) {
      a = prev;
    } else if (rng) {
      a = nn::masked_sample(lp, mask, kActions, *rng);
    } else {
      for (int k = 0; k < kActions; ++k)
        if (mask[k] > 0 && (a < 0 || lp[k] > lp[a])) a = k;
    }
    actions[slot] = a;
    double weight = 1.0;
    const double logp = nn::persistent_log_prob(lp[a], a, prev, persist, &weight);
    d.logp += logp;
    if (logp_av) logp_av[slot] = logp;
  }
  return d;
}

// The joint log-probability of given actions (e.g. a teacher's) under the forward pass in `cache`;
// logp_av[N] receives each activated slot's (0 elsewhere).
inline double log_prob(const nn::SampleCache<float>& cache, const nn::SampleView& s, const int32_t* actions,
                       double* logp_av) {
  for (int k = 0; k < s.N; ++k) logp_av[k] = 0.0;
  double logp = 0.0;
  float lp[kActions];
  for (size_t i = 0; i < cache.query_slot.size(); ++i) {
    const int slot = cache.query_slot[i];
    nn::masked_log_softmax(lp, cache.logits.row(static_cast<long>(i)).data(), s.action_mask + slot * kActions,
                           kActions);
    logp_av[slot] = lp[actions[slot]];
    logp += lp[actions[slot]];
  }
  return logp;
}

// Each activated slot's log-probabilities of every action under the forward pass in `cache`, into
// logp[N x kActions] by slot (-inf for actions the slot may not take; other slots are left as they are).
inline void slot_log_probs(const nn::SampleCache<float>& cache, const nn::SampleView& s, float* logp) {
  for (size_t i = 0; i < cache.query_slot.size(); ++i) {
    const int slot = cache.query_slot[i];
    nn::masked_log_softmax(logp + static_cast<size_t>(slot) * kActions, cache.logits.row(static_cast<long>(i)).data(),
                           s.action_mask + slot * kActions, kActions);
  }
}

inline nn::SampleView sample_view(const ObsView& o, int C, int N) {
  return {o.state_mask, o.features, o.av_mask, o.av_row, o.obs_mask, o.action_mask, C, N};
}

}  // namespace fastsim::rl
