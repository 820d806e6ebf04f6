// The C++ actor-critic in double precision for checking other implementations (the PyTorch reference
// of examples/python): its parameter layout, initialisation, forward pass over a batch of observations,
// and the PPO loss of a batch with its gradient by the hand-written backward (nn::batch_gradient).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "python/src/py_common.hpp"
#include "rl/nn/actor_critic.hpp"
#include "rl/nn/batch_grad.hpp"
#include "rl/nn/ppo_loss.hpp"
#include "rl/ppo/train_config.hpp"
#include "sim/common/error.hpp"

namespace fastsim::py {
namespace {

using Params = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;
using Ints = pyb::array_t<int32_t, pyb::array::c_style | pyb::array::forcecast>;

nn::SampleView sample(const SampleBatch& b, int i) {
  const size_t C = b.C, N = b.N, k = static_cast<size_t>(i);
  return {b.state_mask + k * C,          b.features + k * C * rl::kFeatures, b.av_mask + k * N, b.av_row + k * N,
          b.obs_mask + k * N * C,        b.action_mask + k * N * rl::kActions, b.C, b.N};
}

class Network {
 public:
  explicit Network(const nn::ModelConfig& cfg) : model_(cfg) {}
  const nn::ModelConfig& config() const { return model_.config(); }
  size_t num_params() const { return model_.num_params(); }

  pyb::list layout() const {
    pyb::list l;
    for (const nn::TensorSpec& t : model_.layout().tensors()) l.append(pyb::make_tuple(t.name, t.rows, t.cols, t.offset));
    return l;
  }

  pyb::array_t<double> init(uint64_t seed) const {
    pyb::array_t<double> p(static_cast<pyb::ssize_t>(num_params()));
    model_.init(p.mutable_data(), seed);
    return p;
  }

  // logits [S, N, actions] (masked actions -inf, slots without an activated AV 0) and V [S].
  pyb::tuple forward(const Params& params, const pyb::dict& obs) const {
    check_params(params);
    const SampleBatch b = read_sample_batch(obs);
    const int A = config().actions;
    pyb::array_t<double> logits({b.S, b.N, A}), values(b.S);
    auto L = logits.mutable_unchecked<3>();
    nn::SampleCache<double> c;
    for (int i = 0; i < b.S; ++i) {
      model_.forward(params.data(), sample(b, i), c);
      for (int s = 0; s < b.N; ++s)
        for (int a = 0; a < A; ++a) L(i, s, a) = 0.0;
      for (size_t q = 0; q < c.query_slot.size(); ++q)
        for (int a = 0; a < A; ++a) L(i, c.query_slot[q], a) = c.logits(static_cast<long>(q), a);
      values.mutable_at(i) = c.value;
    }
    return pyb::make_tuple(logits, values);
  }

  // The trainer's PPO loss of a batch: sum over samples of ppo_loss with policy_scale and value_scale,
  // and its gradient with respect to the parameters.
  pyb::tuple ppo_loss_grad(const Params& params, const pyb::dict& obs, const Ints& actions,
                           const Params& old_logp_av, const Params& old_logp, const Params& advantages,
                           const Params& value_targets, double clip, double value_coef, double entropy_coef,
                           const std::string& ratio, double policy_scale, double value_scale) const {
    check_params(params);
    const SampleBatch b = read_sample_batch(obs);
    auto check_len = [&](const pyb::array& a, const char* what, pyb::ssize_t n) {
      if (a.size() != n) throw InputError(std::string(what) + " must have " + std::to_string(n) + " entries");
    };
    check_len(actions, "actions", static_cast<pyb::ssize_t>(b.S) * b.N);
    check_len(old_logp_av, "old_logp_av", static_cast<pyb::ssize_t>(b.S) * b.N);
    check_len(old_logp, "old_logp", b.S);
    check_len(advantages, "advantages", b.S);
    check_len(value_targets, "value_targets", b.S);
    if (ratio != "per_av" && ratio != "joint") throw InputError("ratio must be per_av or joint, got '" + ratio + "'");
    nn::PpoCoefficients k;
    k.clip = clip;
    k.value_coef = value_coef;
    k.entropy_coef = entropy_coef;
    k.ratio = ratio == "joint" ? nn::RatioForm::Joint : nn::RatioForm::PerAv;
    pyb::array_t<double> grads(static_cast<pyb::ssize_t>(num_params()));
    const int N = b.N, A = config().actions;
    double loss = 0.0;
    {
      pyb::gil_scoped_release release;
      loss = nn::batch_gradient<double>(
          model_, params.data(), b.S, [&](int i) { return sample(b, i); },
          [&](int i, const nn::SampleCache<double>& c, nn::Mat<double>& dl, double& dv) {
            const nn::PpoTarget tgt{actions.data() + static_cast<size_t>(i) * N, old_logp.data()[i],
                                    advantages.data()[i], value_targets.data()[i],
                                    old_logp_av.data() + static_cast<size_t>(i) * N};
            return nn::ppo_loss<double>(c, sample(b, i), tgt, k, A, policy_scale, value_scale, &dl, &dv);
          },
          grads.mutable_data());
    }
    return pyb::make_tuple(loss, grads);
  }

 private:
  void check_params(const Params& p) const {
    if (p.ndim() != 1 || static_cast<size_t>(p.size()) != num_params())
      throw InputError("params must be a vector of " + std::to_string(num_params()) + " numbers, got " +
                       std::to_string(p.size()));
  }
  nn::ActorCritic<double> model_;
};

nn::ModelConfig model_config(int d, int heads, int ff, int layers, const std::string& variant, int critic_d,
                             int critic_ff, int critic_heads) {
  nn::ModelConfig m = rl::trainer_model_defaults();
  m.d = d;
  m.heads = heads;
  m.ff = ff;
  m.layers = layers;
  if (variant != "dvc" && variant != "cvc") throw InputError("variant must be dvc or cvc, got '" + variant + "'");
  m.variant = variant == "cvc" ? nn::ActorVariant::CVC : nn::ActorVariant::DVC;
  m.critic_d = critic_d;
  m.critic_ff = critic_ff;
  m.critic_heads = critic_heads;
  return m;
}

}  // namespace

pyb::dict model_config_dict(const nn::ModelConfig& m) {
  pyb::dict d;
  d["features"] = m.features;
  d["actions"] = m.actions;
  d["d"] = m.d;
  d["heads"] = m.heads;
  d["ff"] = m.ff;
  d["layers"] = m.layers;
  d["variant"] = m.variant == nn::ActorVariant::CVC ? "cvc" : "dvc";
  d["critic_d"] = m.critic_width();
  d["critic_ff"] = m.critic_ff_size();
  d["critic_heads"] = m.critic_head_count();
  return d;
}

void bind_network(pyb::module_& m) {
  const nn::ModelConfig def = rl::trainer_model_defaults();
  pyb::class_<Network>(m, "Network", "The C++ actor-critic of SPEC 6 in double precision (for checks).")
      .def(pyb::init([](int d, int heads, int ff, int layers, const std::string& variant, int cd, int cff, int ch) {
             return std::make_unique<Network>(model_config(d, heads, ff, layers, variant, cd, cff, ch));
           }),
           pyb::arg("d") = def.d, pyb::arg("heads") = def.heads, pyb::arg("ff") = def.ff,
           pyb::arg("layers") = def.layers, pyb::arg("variant") = "dvc", pyb::arg("critic_d") = def.critic_d,
           pyb::arg("critic_ff") = def.critic_ff, pyb::arg("critic_heads") = def.critic_heads)
      .def_property_readonly("config", [](const Network& n) { return model_config_dict(n.config()); })
      .def_property_readonly("num_params", &Network::num_params)
      .def("layout", &Network::layout)
      .def("init", &Network::init, pyb::arg("seed"))
      .def("forward", &Network::forward, pyb::arg("params"), pyb::arg("obs"))
      .def("ppo_loss_grad", &Network::ppo_loss_grad, pyb::arg("params"), pyb::arg("obs"), pyb::arg("actions"),
           pyb::arg("old_logp_av"), pyb::arg("old_logp"), pyb::arg("advantages"), pyb::arg("value_targets"),
           pyb::arg("clip") = 0.2, pyb::arg("value_coef") = 0.5, pyb::arg("entropy_coef") = 0.001,
           pyb::arg("ratio") = "per_av", pyb::arg("policy_scale") = 1.0, pyb::arg("value_scale") = 1.0);
}

}  // namespace fastsim::py
