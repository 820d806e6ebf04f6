// Gradient of a loss summed over a batch of samples, OpenMP-parallel over samples. Samples are split
// into a fixed number of chunks independent of the thread count; each chunk accumulates into its own
// buffer in sample order and the chunks are summed in chunk order, so the result is bit-identical
// with any number of threads.
#pragma once
#include <chrono>
#include <functional>
#include <vector>

#include "rl/nn/actor_critic.hpp"

namespace fastsim::nn {

constexpr int kGradChunks = 16;

// Thread-seconds spent in the forward passes (with the loss) and in the backward passes, summed over
// the threads (for the time split of fastsim-bench --only train).
struct GradTiming {
  double forward_s = 0.0, backward_s = 0.0;
};

// loss_grad(sample, cache, dlogits, dvalue) fills the loss gradient of one sample after its forward
// pass and returns its loss. Returns the summed loss; grads (size = num_params) is overwritten.
template <class T>
double batch_gradient(const ActorCritic<T>& model, const T* params, int num_samples,
                      const std::function<SampleView(int)>& sample,
                      const std::function<double(int, const SampleCache<T>&, Mat<T>&, T&)>& loss_grad, T* grads,
                      GradTiming* timing = nullptr) {
  using Clock = std::chrono::steady_clock;
  const size_t n = model.num_params();
  const int chunks = std::min(kGradChunks, std::max(1, num_samples));
  std::vector<ParamVector<T>> chunk_grads(chunks, ParamVector<T>(n, T(0)));
  std::vector<double> chunk_loss(chunks, 0.0), chunk_fwd_s(chunks, 0.0), chunk_bwd_s(chunks, 0.0);
  ParamVector<T> transposed(n);  // the weights transposed once for every sample's backward
  model.transpose_weights(params, transposed.data());
#pragma omp parallel for schedule(dynamic, 1)
  for (int ch = 0; ch < chunks; ++ch) {
    SampleCache<T> cache;
    Mat<T> dlogits;
    for (int i = ch; i < num_samples; i += chunks) {
      const auto t0 = Clock::now();
      const SampleView s = sample(i);
      model.forward(params, s, cache);
      T dvalue = 0;
      chunk_loss[ch] += loss_grad(i, cache, dlogits, dvalue);
      const auto t1 = Clock::now();
      model.backward(params, transposed.data(), chunk_grads[ch].data(), s, cache, dlogits, dvalue);
      chunk_fwd_s[ch] += std::chrono::duration<double>(t1 - t0).count();
      chunk_bwd_s[ch] += std::chrono::duration<double>(Clock::now() - t1).count();
    }
  }
  if (timing)
    for (int ch = 0; ch < chunks; ++ch) {
      timing->forward_s += chunk_fwd_s[ch];
      timing->backward_s += chunk_bwd_s[ch];
    }
  double loss = 0.0;
  for (size_t k = 0; k < n; ++k) grads[k] = T(0);
  for (int ch = 0; ch < chunks; ++ch) {
    loss += chunk_loss[ch];
    for (size_t k = 0; k < n; ++k) grads[k] += chunk_grads[ch][k];
  }
  return loss;
}

}  // namespace fastsim::nn
