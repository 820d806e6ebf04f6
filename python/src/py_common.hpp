// What the bindings share: keyword options, NumPy arrays over buffers that C++ owns (a view keeps its
// owner alive through a capsule holding a shared_ptr, so an array a user kept stays valid after the
// environment is closed or collected), batches of observations handed in from Python.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <vector>

#include "python/src/options.hpp"
#include "rl/vec_env.hpp"

namespace fastsim::py {

namespace pyb = pybind11;

template <class Owner>
pyb::capsule owner_capsule(const std::shared_ptr<Owner>& owner) {
  return pyb::capsule(new std::shared_ptr<Owner>(owner),
                      [](void* p) { delete static_cast<std::shared_ptr<Owner>*>(p); });
}

// A C-contiguous view of `data` with `shape`, of NumPy's dtype `dtype` (e.g. bool over uint8 storage).
template <class T>
pyb::array view_array(const pyb::dtype& dtype, std::vector<pyb::ssize_t> shape, T* data, const pyb::capsule& base) {
  std::vector<pyb::ssize_t> strides(shape.size());
  pyb::ssize_t s = sizeof(T);
  for (size_t k = shape.size(); k-- > 0;) {
    strides[k] = s;
    s *= shape[k];
  }
  return pyb::array(dtype, shape, strides, data, base);
}

template <class T>
pyb::array view_array(std::vector<pyb::ssize_t> shape, T* data, const pyb::capsule& base) {
  return view_array(pyb::dtype::of<T>(), std::move(shape), data, base);
}

// The observation dict of SPEC 5 over a batch's buffers: state_mask [B, C], features [B, C, 8],
// av_mask [B, N], av_row [B, N], obs_mask [B, N, C], action_mask [B, N, 6].
pyb::dict observation_views(rl::BatchBuffers& b, const pyb::capsule& base);

// A caller's batch of observations (the dict above, or one environment's without the leading B) as a
// list of per-sample pointers; checks every array's shape and dtype (ValueError naming the key).
struct SampleBatch {
  std::vector<pyb::array> keep;  // converted arrays, alive while the pointers are used
  const float *state_mask, *features, *av_mask, *obs_mask, *action_mask;
  const int32_t* av_row;
  int S = 0, C = 0, N = 0;
  bool batched = true;  // false: one sample without the leading axis
};
SampleBatch read_sample_batch(const pyb::dict& obs);

// The environment options from keyword arguments (map, num_envs, av_share, obs_range, variant, split,
// seed, cf, threads, demand, episode_duration, conservative_avs, reward_form, maps_dir); an unknown key
// or a value of the wrong type is an InputError naming it.
EnvOptions options_from_kwargs(const pyb::dict& kw);

}  // namespace fastsim::py
