// The PPO loss of one sample (clipped surrogate, squared value error, entropy bonus) and its gradient
// with respect to the logits and V. The surrogate is taken per activated AV by default: each AV's own
// probability ratio is clipped, as in PPO with a shared policy over many agents (MAPPO). The joint
// ratio over all activated AVs (a product of ~20 ratios) leaves the clip range after a tiny change of
// each AV's policy, so its clipping either stops all learning on a sample or, from the other side,
// lets the joint KL run away (the collapse of issue 15); it is kept as an option for comparison.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "rl/nn/actor_critic.hpp"
#include "rl/nn/categorical.hpp"

namespace fastsim::nn {

enum class RatioForm : uint8_t { PerAv = 0, Joint = 1 };

struct PpoCoefficients {
  double clip = 0.2;
  double value_coef = 0.5;
  double entropy_coef = 0.001;  // 0.01 (SPEC §7's start) drifts the prior to uniform: A/B in issue 15's note
  RatioForm ratio = RatioForm::PerAv;
  // Persistent exploration: an AV that decided in the previous step keeps that action with this
  // probability instead of sampling anew, so a stop lasts 1 / (1 - persist) s on average instead of
  // one step. The behaviour policy is the mixture persist [a == prev] + (1 - persist) pi(a), and the
  // surrogate's ratios are of that mixture (persistent_log_prob).
  double persist = 0.0;
  // A KL penalty kl_coef sum_i KL(q_i || pi_i) over the activated AVs, q_i a reference distribution
  // given per slot (PpoTarget::ref_logp): the rollout policy's (RLlib's adaptive KL penalty) or an
  // imitated student's (fine-tuning that keeps what imitation found). 0: none.
  double kl_coef = 0.0;
};

// log(persist [a == prev] + (1 - persist) pi(a)) from lp = log pi(a), and its derivative with respect to
// lp (the weight of the policy's own gradient). prev < 0 (the AV did not decide in the previous step) or
// persist 0: the policy's own log pi(a), weight 1.
inline double persistent_log_prob(double lp, int a, int prev, double persist, double* weight) {
  if (persist <= 0.0 || prev < 0) {
    *weight = 1.0;
    return lp;
  }
  const double own = (1.0 - persist) * std::exp(lp);
  const double p = own + (a == prev ? persist : 0.0);
  *weight = own / p;
  return std::log(p);
}

struct PpoTarget {
  const int32_t* actions = nullptr;  // [N] action taken per AV slot
  double old_logp = 0.0;             // joint log-probability when the action was sampled
  double advantage = 0.0;
  double value_target = 0.0;            // in the critic's (normalised) units
  const double* old_logp_av = nullptr;  // [N] each slot's log-probability when sampled (PerAv)
  const int32_t* prev_actions = nullptr;  // [N] each slot's action of the previous step (-1: none); persist
  const float* ref_logp = nullptr;  // [N x actions] each slot's reference log-probabilities (kl_coef > 0)
};

struct PpoTerms {
  double policy = 0.0;   // surrogate term (summed over AVs for PerAv)
  double value = 0.0;    // squared value error
  double entropy = 0.0;  // summed over the activated AVs
  double logp = 0.0, ratio = 1.0;  // joint
  double kl_av = 0.0;    // sum over AVs of (r - 1) - log r, the per-AV approximate KL(old || new)
  double kl_ref = 0.0;   // sum over AVs of the exact KL(q || pi) to the reference (with ref_logp, in PPO)
  int clipped_avs = 0;   // AVs whose clipped branch was taken (PerAv), or all of them (Joint)
  int num_avs = 0;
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

// dlogits of policy_scale * (sum_i w_i logp_i - c_e sum_i H_i) over the sample's activated AVs, given
// each AV's weight w_i = dloss/dlogp_i (dlogp) and its log-probabilities lp [nq x actions].
template <class T>
void policy_dlogits(const SampleCache<T>& c, const SampleView& s, const int32_t* actions, const Mat<T>& lp,
                    const std::vector<double>& dlogp, double entropy_coef, double policy_scale, int num_actions,
                    Mat<T>* dlogits) {
  const int nq = static_cast<int>(c.query_slot.size());
  dlogits->setZero(nq, num_actions);
  for (int i = 0; i < nq; ++i) {
    const float* mask = s.action_mask + c.query_slot[i] * num_actions;
    const int a_taken = actions[c.query_slot[i]];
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
      (*dlogits)(i, a) = static_cast<T>(policy_scale * (dlogp[i] * d_logp - entropy_coef * d_ent));
    }
  }
}

// sum_i KL(q_i || pi_i) = sum_i sum_a q_ia (log q_ia - log pi_ia) over the allowed actions, q from
// ref_logp [N x actions] by slot, log pi from lp [nq x actions]; with dlogits, adds
// scale * dKL/dlogit_ia = scale * (pi_ia - q_ia) (q and pi both sum to 1 over the allowed actions).
template <class T>
double reference_kl(const SampleCache<T>& c, const SampleView& s, const float* ref_logp, const Mat<T>& lp,
                    int num_actions, double scale, Mat<T>* dlogits) {
  const int nq = static_cast<int>(c.query_slot.size());
  double kl = 0.0;
  for (int i = 0; i < nq; ++i) {
    const int slot = c.query_slot[i];
    const float* mask = s.action_mask + slot * num_actions;
    const float* ref = ref_logp + static_cast<size_t>(slot) * num_actions;
    for (int a = 0; a < num_actions; ++a) {
      if (!(mask[a] > 0)) continue;
      const double lq = ref[a], lpi = lp(i, a), q = std::exp(lq);
      kl += q * (lq - lpi);
      if (dlogits) (*dlogits)(i, a) += static_cast<T>(scale * (std::exp(lpi) - q));
    }
  }
  return kl;
}

enum class PolicyObjective : uint8_t { ClippedSurrogate, Imitation };

// The policy term (PPO's clipped surrogate, or the imitation cross-entropy) with the entropy bonus and
// the value loss of one sample, and their gradient with respect to the logits and V:
//   loss = policy_scale * (policy - c_e H + c_kl KL(q || pi)) + value_scale * c_v (V - R)^2
// (the KL penalty in PPO only, with tgt.ref_logp and k.kl_coef > 0).
template <class T>
double policy_value_loss(const SampleCache<T>& c, const SampleView& s, const PpoTarget& tgt,
                         const PpoCoefficients& k, PolicyObjective objective, int num_actions, double policy_scale,
                         double value_scale, Mat<T>* dlogits, T* dvalue, PpoTerms* terms) {
  const int nq = static_cast<int>(c.query_slot.size());
  double logp = 0.0, entropy = 0.0;
  Mat<T> lp;
  joint_logp_entropy(c, s, tgt.actions, num_actions, &logp, &entropy, &lp);
  const bool imitation = objective == PolicyObjective::Imitation;
  const double A = tgt.advantage;
  PpoTerms t;
  t.num_avs = nq;
  t.entropy = entropy;
  t.logp = logp;
  // d(policy)/d(logp_i) per AV: imitation -1; the surrogate's unclipped branch -A r, the clipped one 0.
  std::vector<double> dlogp(nq, imitation ? -1.0 : 0.0);
  auto clipped_term = [&](double ratio, double* d) {
    const double surr1 = ratio * A, surr2 = std::clamp(ratio, 1.0 - k.clip, 1.0 + k.clip) * A;
    *d = surr1 <= surr2 ? -A * ratio : 0.0;
    return std::make_pair(-std::min(surr1, surr2), surr2 < surr1);
  };
  // The behaviour's log-probability per AV (the persistent mixture's when PPO explores with persist) and
  // its derivative with respect to the policy's own log pi(a_i).
  std::vector<double> weight(nq, 1.0);
  double mix_logp = 0.0;
  for (int i = 0; i < nq; ++i) {
    const int slot = c.query_slot[i], a = tgt.actions[slot];
    const int prev = !imitation && tgt.prev_actions ? tgt.prev_actions[slot] : -1;
    const double lm = persistent_log_prob(static_cast<double>(lp(i, a)), a, prev, k.persist, &weight[i]);
    mix_logp += lm;
    const double old_i = tgt.old_logp_av ? tgt.old_logp_av[slot] : 0.0;
    const double lr = lm - old_i;
    t.kl_av += std::expm1(lr) - lr;
    if (imitation || k.ratio != RatioForm::PerAv) continue;
    const auto [term, clipped] = clipped_term(std::exp(lr), &dlogp[i]);
    t.policy += term;
    t.clipped_avs += clipped ? 1 : 0;
  }
  if (imitation) {
    t.policy = -logp;  // the cross-entropy of the teacher's actions, summed over the AVs
  } else {
    t.logp = mix_logp;
    t.ratio = std::exp(mix_logp - tgt.old_logp);
    if (k.ratio == RatioForm::Joint) {
      double d = 0.0;
      const auto [term, clipped] = clipped_term(t.ratio, &d);
      t.policy = term;
      t.clipped = clipped;
      t.clipped_avs = clipped ? nq : 0;
      std::fill(dlogp.begin(), dlogp.end(), d);
    }
  }
  // d(policy)/d(log pi(a_i)) = d(policy)/d(mixture log-prob) * d(mixture)/d(log pi(a_i)).
  for (int i = 0; i < nq; ++i) dlogp[i] *= weight[i];
  const double verr = static_cast<double>(c.value) - tgt.value_target;
  t.value = verr * verr;
  if (dlogits) policy_dlogits(c, s, tgt.actions, lp, dlogp, k.entropy_coef, policy_scale, num_actions, dlogits);
  // Measured wherever a reference is given (also at a coefficient of 0), penalised where kl_coef > 0.
  const bool penalised = !imitation && k.kl_coef > 0 && tgt.ref_logp;
  if (!imitation && tgt.ref_logp)
    t.kl_ref = reference_kl(c, s, tgt.ref_logp, lp, num_actions, policy_scale * k.kl_coef, penalised ? dlogits : nullptr);
  const double loss = policy_scale * (t.policy - k.entropy_coef * entropy + (penalised ? k.kl_coef * t.kl_ref : 0.0)) +
                      value_scale * k.value_coef * t.value;
  if (terms) *terms = t;
  if (dvalue) *dvalue = static_cast<T>(value_scale * 2.0 * k.value_coef * verr);
  return loss;
}

// PPO: policy = the clipped surrogate (plus kl_coef sum_i KL(q_i || pi_i) with a reference),
//   PerAv: sum_i -min(r_i A, clip(r_i) A), r_i = pi(a_i) / pi_old(a_i) per activated AV i;
//   Joint: -min(r A, clip(r) A), r = prod_i r_i.
template <class T>
double ppo_loss(const SampleCache<T>& c, const SampleView& s, const PpoTarget& tgt, const PpoCoefficients& k,
                int num_actions, double policy_scale, double value_scale, Mat<T>* dlogits, T* dvalue,
                PpoTerms* terms = nullptr) {
  return policy_value_loss(c, s, tgt, k, PolicyObjective::ClippedSurrogate, num_actions, policy_scale, value_scale,
                           dlogits, dvalue, terms);
}

// Imitation (behaviour cloning) of a teacher's actions tgt.actions: policy = sum_i -log pi(a_i);
// kl_av compares with tgt.old_logp_av as PPO does.
template <class T>
double imitation_loss(const SampleCache<T>& c, const SampleView& s, const PpoTarget& tgt, const PpoCoefficients& k,
                      int num_actions, double policy_scale, double value_scale, Mat<T>* dlogits, T* dvalue,
                      PpoTerms* terms = nullptr) {
  return policy_value_loss(c, s, tgt, k, PolicyObjective::Imitation, num_actions, policy_scale, value_scale, dlogits,
                           dvalue, terms);
}

}  // namespace fastsim::nn
