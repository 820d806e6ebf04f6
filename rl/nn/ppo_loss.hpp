// The PPO loss of one sample (clipped surrogate on the joint log-probability of the activated AVs'
// actions, squared value error, entropy bonus) and its gradient with respect to the logits and V.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "rl/nn/actor_critic.hpp"
#include "rl/nn/categorical.hpp"

namespace fastsim::nn {

struct PpoCoefficients {
  double clip = 0.2;
  double value_coef = 0.5;
  double entropy_coef = 0.01;
};

struct PpoTarget {
  const int32_t* actions = nullptr;  // [N] action taken per AV slot
  double old_logp = 0.0;             // joint log-probability when the action was sampled
  double advantage = 0.0;
  double value_target = 0.0;
};

struct PpoTerms {
  double policy = 0.0, value = 0.0, entropy = 0.0, logp = 0.0, ratio = 1.0;
  bool clipped = false;
};

// Joint log-probability and entropy of the sample's activated AVs (0 and 0 with none).
template <class T>
void joint_logp_entropy(const SampleCache<T>& c, const SampleView& s, const int32_t* actions, int num_actions,
                        double* logp, double* entropy, Mat<T>* per_av_logp = nullptr) {
  const int nq = static_cast<int>(c.query_slot.size());
  Mat<T> lp(nq, num_actions);
  *logp = 0.0;
  *entropy = 0.0;
  for (int i = 0; i < nq; ++i) {
    const float* mask = s.action_mask + c.query_slot[i] * num_actions;
    masked_log_softmax(lp.row(i).data(), c.logits.row(i).data(), mask, num_actions);
    *logp += lp(i, actions[c.query_slot[i]]);
    *entropy += masked_entropy(lp.row(i).data(), mask, num_actions);
  }
  if (per_av_logp) *per_av_logp = lp;
}

// loss = scale * (-min(r A, clip(r) A) + c_v (V - R)^2 - c_e H); writes dlogits and dvalue.
template <class T>
double ppo_loss(const SampleCache<T>& c, const SampleView& s, const PpoTarget& tgt, const PpoCoefficients& k,
                int num_actions, double scale, Mat<T>* dlogits, T* dvalue, PpoTerms* terms = nullptr) {
  const int nq = static_cast<int>(c.query_slot.size());
  double logp = 0.0, entropy = 0.0;
  Mat<T> lp;
  joint_logp_entropy(c, s, tgt.actions, num_actions, &logp, &entropy, &lp);
  const double ratio = std::exp(logp - tgt.old_logp);
  const double surr1 = ratio * tgt.advantage;
  const double surr2 = std::clamp(ratio, 1.0 - k.clip, 1.0 + k.clip) * tgt.advantage;
  const double policy = -std::min(surr1, surr2);
  const double verr = static_cast<double>(c.value) - tgt.value_target;
  const double loss = scale * (policy + k.value_coef * verr * verr - k.entropy_coef * entropy);
  if (terms) *terms = {policy, verr * verr, entropy, logp, ratio, surr2 < surr1};
  if (dlogits) {
    // d(-min(surr1, surr2))/dlogp: the unclipped branch carries -A r, the clipped one nothing.
    const double dlogp = surr1 <= surr2 ? -tgt.advantage * ratio : 0.0;
    dlogits->setZero(nq, num_actions);
    for (int i = 0; i < nq; ++i) {
      const float* mask = s.action_mask + c.query_slot[i] * num_actions;
      const int a_taken = tgt.actions[c.query_slot[i]];
      double h = 0.0;
      for (int a = 0; a < num_actions; ++a)
        if (mask[a] > 0) h -= std::exp(static_cast<double>(lp(i, a))) * lp(i, a);
      for (int a = 0; a < num_actions; ++a) {
        if (!(mask[a] > 0)) continue;
        const double pi = std::exp(static_cast<double>(lp(i, a)));
        // logp_i = logit_a_taken - lse  =>  dlogp_i/dlogit_a = [a == taken] - pi_a
        const double d_logp = (a == a_taken ? 1.0 : 0.0) - pi;
        // H_i = -sum pi log pi  =>  dH_i/dlogit_a = -pi_a (log pi_a + H_i)
        const double d_ent = -pi * (static_cast<double>(lp(i, a)) + h);
        (*dlogits)(i, a) = static_cast<T>(scale * (dlogp * d_logp - k.entropy_coef * d_ent));
      }
    }
  }
  if (dvalue) *dvalue = static_cast<T>(scale * 2.0 * k.value_coef * verr);
  return loss;
}

}  // namespace fastsim::nn
