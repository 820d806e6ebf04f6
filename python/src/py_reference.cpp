// A reference run for the tests: the same environments as fastsim.VecEnv, stepped one rl::Env at a time
// in a plain loop (no rl::VecEnv, no OpenMP, no views) with every result copied into fresh arrays, so
// that a test can check the views, the batched layout and the automatic reset against it step by step.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <vector>

#include "python/src/py_common.hpp"
#include "rl/env.hpp"
#include "sim/common/error.hpp"

namespace fastsim::py {
namespace {

class ReferenceRun {
 public:
  explicit ReferenceRun(const EnvOptions& o) : setup_(make_env_setup(o)) {
    const int B = o.num_envs;
    for (int b = 0; b < B; ++b) envs_.push_back(std::make_unique<rl::Env>(setup_->map, setup_->routes, setup_->cfg, b, B));
  }

  // Copies of every environment's tensors, stacked [B, ...].
  pyb::dict observe() const {
    const int B = static_cast<int>(envs_.size()), C = envs_[0]->C(), N = envs_[0]->N();
    auto buf = std::make_shared<rl::BatchBuffers>(B, C, N);
    for (int b = 0; b < B; ++b) envs_[b]->observe(buf->view().at(b));
    return copies(buf, false);
  }

  // Steps each environment with its row of actions [B, N]; returns (rewards, truncated, final
  // observations of the envs that ended, by env index).
  pyb::tuple step(const pyb::array_t<int32_t, pyb::array::c_style | pyb::array::forcecast>& actions) {
    const int B = static_cast<int>(envs_.size()), N = envs_[0]->N();
    if (actions.ndim() != 2 || actions.shape(0) != B || actions.shape(1) != N)
      throw InputError("reference run: actions must have shape [B, N]");
    pyb::array_t<float> rewards(B);
    pyb::array_t<bool> truncated(B);
    pyb::dict finals;
    for (int b = 0; b < B; ++b) {
      const rl::StepResult r = envs_[b]->step(actions.data() + static_cast<size_t>(b) * N);
      rewards.mutable_at(b) = static_cast<float>(r.reward);
      truncated.mutable_at(b) = r.truncated;
      if (r.truncated) {
        finals[pyb::int_(b)] = observe_one(b);
        envs_[b]->reset_next();
      }
    }
    return pyb::make_tuple(rewards, truncated, finals);
  }

 private:
  pyb::dict observe_one(int b) const {
    auto buf = std::make_shared<rl::BatchBuffers>(1, envs_[b]->C(), envs_[b]->N());
    envs_[b]->observe(buf->view().at(0));
    return copies(buf, true);
  }

  // Copies of the views of buf (of its first environment without the leading axis: single).
  static pyb::dict copies(const std::shared_ptr<rl::BatchBuffers>& buf, bool single) {
    const pyb::dict d = observation_views(*buf, owner_capsule(buf));
    pyb::dict out;
    for (const auto& [k, v] : d) out[k] = (single ? v.attr("__getitem__")(0) : v).attr("copy")();
    return out;
  }

  std::shared_ptr<const EnvSetup> setup_;
  std::vector<std::unique_ptr<rl::Env>> envs_;
};

}  // namespace

void bind_reference(pyb::module_& m) {
  pyb::class_<ReferenceRun>(m, "ReferenceRun")
      .def(pyb::init([](const pyb::dict& kw) { return std::make_unique<ReferenceRun>(options_from_kwargs(kw)); }))
      .def("observe", &ReferenceRun::observe)
      .def("step", &ReferenceRun::step);
}

}  // namespace fastsim::py
