// fastsim.load_policy: a trained policy (policy.bin or checkpoint.bin of fastsim-train) acting on
// observations in the env's layout, greedily or sampling with its own seeded RNG (rl/ppo/policy.hpp's act,
// the code fastsim-eval runs).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "python/src/py_common.hpp"
#include "rl/ppo/loaded_policy.hpp"
#include "rl/ppo/policy.hpp"
#include "sim/common/rng_streams.hpp"

namespace fastsim::py {

pyb::dict model_config_dict(const nn::ModelConfig& m);  // py_network.cpp

namespace {

class Policy {
 public:
  Policy(const std::string& path, uint64_t seed) : p_(rl::load_policy(path)), rng_(seed, 0) {}

  // actions [S, N] (-1 for slots without an activated AV), the joint log-probability [S] and V [S];
  // without the leading axis for one environment's observation.
  pyb::tuple act(const pyb::dict& obs, bool greedy) {
    const SampleBatch b = read_sample_batch(obs);
    pyb::array_t<int32_t> actions({b.S, b.N});
    pyb::array_t<double> logp(b.S), value(b.S);
    for (int i = 0; i < b.S; ++i) {
      const size_t C = b.C, N = b.N, k = static_cast<size_t>(i);
      const nn::SampleView s{b.state_mask + k * C, b.features + k * C * rl::kFeatures, b.av_mask + k * N,
                             b.av_row + k * N,     b.obs_mask + k * N * C,             b.action_mask + k * N * rl::kActions,
                             b.C,                  b.N};
      const rl::Decision d = rl::act(*p_.model, p_.params.data(), s, cache_, greedy ? nullptr : &rng_,
                                     actions.mutable_data() + k * N);
      logp.mutable_at(i) = d.logp;
      value.mutable_at(i) = d.value;
    }
    if (b.batched) return pyb::make_tuple(actions, logp, value);
    return pyb::make_tuple(actions.attr("__getitem__")(0), logp.attr("__getitem__")(0), value.attr("__getitem__")(0));
  }

  std::string run_json() const { return rl::to_json(p_.run).dump(); }
  pyb::dict model() const { return model_config_dict(p_.model_config); }
  pyb::array_t<float> params() const {
    pyb::array_t<float> a(static_cast<pyb::ssize_t>(p_.params.size()));
    std::copy(p_.params.begin(), p_.params.end(), a.mutable_data());
    return a;
  }

 private:
  rl::LoadedPolicy p_;
  Rng rng_;
  nn::SampleCache<float> cache_;
};

}  // namespace

void bind_policy(pyb::module_& m) {
  pyb::class_<Policy>(m, "Policy", "A trained policy read from a policy.bin or checkpoint.bin of fastsim-train.")
      .def(pyb::init<const std::string&, uint64_t>(), pyb::arg("path"), pyb::arg("seed") = 1)
      .def("act", &Policy::act, pyb::arg("obs"), pyb::arg("greedy") = true)
      .def_property_readonly("run_json", &Policy::run_json)
      .def_property_readonly("model", &Policy::model)
      .def_property_readonly("params", &Policy::params);
}

}  // namespace fastsim::py
