// Masked (multi-)categorical distributions over the AVs' actions: masked actions have probability 0,
// are never sampled, and contribute nothing to log-probability or entropy.
#pragma once
#include <cmath>
#include <limits>

#include "sim/common/rng.hpp"

namespace fastsim::nn {

// Log-softmax of one AV's logits over the allowed actions (mask[k] > 0); masked entries get -inf.
template <class T>
void masked_log_softmax(T* logp, const T* logits, const float* mask, int k) {
  T mx = -std::numeric_limits<T>::infinity();
  for (int a = 0; a < k; ++a)
    if (mask[a] > 0) mx = std::max(mx, logits[a]);
  T sum = 0;
  for (int a = 0; a < k; ++a)
    if (mask[a] > 0) sum += std::exp(logits[a] - mx);
  const T lse = mx + std::log(sum);
  for (int a = 0; a < k; ++a) logp[a] = mask[a] > 0 ? logits[a] - lse : -std::numeric_limits<T>::infinity();
}

// Entropy of one AV's distribution from its log-probabilities.
template <class T>
T masked_entropy(const T* logp, const float* mask, int k) {
  T h = 0;
  for (int a = 0; a < k; ++a)
    if (mask[a] > 0) h -= std::exp(logp[a]) * logp[a];
  return h;
}

// Draws an allowed action with the explicit RNG (inverse CDF).
template <class T>
int masked_sample(const T* logp, const float* mask, int k, Rng& rng) {
  const double u = rng.uniform();
  double c = 0.0;
  int last = -1;
  for (int a = 0; a < k; ++a) {
    if (!(mask[a] > 0)) continue;
    last = a;
    c += std::exp(static_cast<double>(logp[a]));
    if (u < c) return a;
  }
  return last;  // rounding: the CDF ends a hair below 1
}

}  // namespace fastsim::nn
