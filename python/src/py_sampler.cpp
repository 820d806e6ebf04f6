// fastsim.MaskedSampler: uniformly random allowed actions for the activated AVs of an observation,
// drawn in C++ with fastsim's explicit RNG. The NumPy version (fastsim.sample_masked_actions) is most
// of Python's share of a VecEnv step; this one took less than half its time (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "python/src/py_common.hpp"
#include "sim/common/rng.hpp"

namespace fastsim::py {
namespace {

class MaskedSampler {
 public:
  explicit MaskedSampler(uint64_t seed) : rng_(seed, 0) {}

  // actions [B, N] (or [N] for one environment's observation): -1 for slots without an activated AV.
  pyb::array_t<int32_t> sample(const pyb::dict& obs) {
    const SampleBatch b = read_sample_batch(obs);
    pyb::array_t<int32_t> out = b.batched ? pyb::array_t<int32_t>({b.S, b.N}) : pyb::array_t<int32_t>(b.N);
    int32_t* a = out.mutable_data();
    for (size_t k = 0; k < static_cast<size_t>(b.S) * b.N; ++k) {
      a[k] = -1;
      if (!(b.av_mask[k] > 0)) continue;
      const float* m = b.action_mask + k * rl::kActions;
      int allowed = 0;
      for (int x = 0; x < rl::kActions; ++x) allowed += m[x] > 0 ? 1 : 0;
      if (allowed == 0) continue;
      int pick = static_cast<int>(rng_.uniform() * allowed);
      if (pick >= allowed) pick = allowed - 1;  // uniform() < 1, kept safe against rounding
      for (int x = 0; x < rl::kActions; ++x)
        if (m[x] > 0 && pick-- == 0) {
          a[k] = x;
          break;
        }
    }
    return out;
  }

 private:
  Rng rng_;
};

}  // namespace

void bind_sampler(pyb::module_& m) {
  pyb::class_<MaskedSampler>(m, "MaskedSampler", "Uniformly random allowed actions, drawn in C++.")
      .def(pyb::init<uint64_t>(), pyb::arg("seed") = 1)
      .def("__call__", &MaskedSampler::sample, pyb::arg("obs"));
}

}  // namespace fastsim::py
