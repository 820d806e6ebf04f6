// Adam over the parameter buffer, with global gradient-norm clipping. Sums run in a fixed order, so an
// update is bit-identical whatever the thread count.
#pragma once
#include <cstddef>
#include <vector>

namespace fastsim::nn {

struct AdamConfig {
  double lr = 3e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double max_grad_norm = 0.5;  // <= 0 disables clipping
};

template <class T>
struct AdamState {
  std::vector<T> m, v;
  long long step = 0;
  void resize(size_t n) {
    m.assign(n, T(0));
    v.assign(n, T(0));
    step = 0;
  }
};

// Scales g so that its L2 norm is at most max_norm; returns the norm before clipping.
template <class T>
double clip_grad_norm(T* g, size_t n, double max_norm);

template <class T>
void adam_update(T* params, const T* grads, size_t n, AdamState<T>& state, const AdamConfig& cfg);

}  // namespace fastsim::nn
