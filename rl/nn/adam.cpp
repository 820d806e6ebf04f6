// Adam (Kingma & Ba) with bias correction.
#include "rl/nn/adam.hpp"

#include <cmath>

namespace fastsim::nn {

template <class T>
double clip_grad_norm(T* g, size_t n, double max_norm) {
  double sq = 0.0;
  for (size_t i = 0; i < n; ++i) sq += static_cast<double>(g[i]) * g[i];
  const double norm = std::sqrt(sq);
  if (max_norm > 0.0 && norm > max_norm) {
    const T s = static_cast<T>(max_norm / (norm + 1e-12));
    for (size_t i = 0; i < n; ++i) g[i] *= s;
  }
  return norm;
}

template <class T>
void adam_update(T* params, const T* grads, size_t n, AdamState<T>& st, const AdamConfig& cfg) {
  if (st.m.size() != n) st.resize(n);
  ++st.step;
  const double bc1 = 1.0 - std::pow(cfg.beta1, static_cast<double>(st.step));
  const double bc2 = 1.0 - std::pow(cfg.beta2, static_cast<double>(st.step));
  const T b1 = static_cast<T>(cfg.beta1), b2 = static_cast<T>(cfg.beta2);
  const T step_size = static_cast<T>(cfg.lr / bc1), eps = static_cast<T>(cfg.eps);
  const T inv_sqrt_bc2 = static_cast<T>(1.0 / std::sqrt(bc2));
  for (size_t i = 0; i < n; ++i) {
    st.m[i] = b1 * st.m[i] + (T(1) - b1) * grads[i];
    st.v[i] = b2 * st.v[i] + (T(1) - b2) * grads[i] * grads[i];
    params[i] -= step_size * st.m[i] / (std::sqrt(st.v[i]) * inv_sqrt_bc2 + eps);
  }
}

template double clip_grad_norm<float>(float*, size_t, double);
template double clip_grad_norm<double>(double*, size_t, double);
template void adam_update<float>(float*, const float*, size_t, AdamState<float>&, const AdamConfig&);
template void adam_update<double>(double*, const double*, size_t, AdamState<double>&, const AdamConfig&);

}  // namespace fastsim::nn
