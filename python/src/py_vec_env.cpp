// fastsim.VecEnv over rl::VecEnv.
#include "python/src/py_vec_env.hpp"

#include <omp.h>
#include <pybind11/stl.h>

#include <string>

#include "python/src/py_common.hpp"
#include "sim/common/error.hpp"

namespace fastsim::py {

PyVecEnv::PyVecEnv(const EnvOptions& o) : setup_(make_env_setup(o)), cfg_(setup_->cfg) {
  venv_ = std::make_unique<rl::VecEnv>(setup_->map, setup_->routes, cfg_, o.num_envs);
  B_ = venv_->size();
  C_ = venv_->C();
  N_ = venv_->N();
  buf_ = std::make_shared<VecEnvBuffers>(B_, C_, N_);
  const pyb::capsule base = owner_capsule(buf_);
  obs_ = observation_views(buf_->obs, base);
  final_obs_ = observation_views(buf_->final_obs, base);
  rewards_ = view_array({B_}, buf_->rewards.data(), base);
  truncated_ = view_array(pyb::dtype("bool"), {B_}, buf_->truncated.data(), base);
  terminated_ = view_array(pyb::dtype("bool"), {B_}, buf_->terminated.data(), base);
  agent_ids_ = view_array({B_, N_}, buf_->agent_ids.data(), base);
  // Gymnasium's vector envs: the final observation of the envs that just ended, and which ones did.
  info_["final_observation"] = final_obs_;
  info_["_final_observation"] = truncated_;
  venv_->observe(buf_->obs.view());
}

void PyVecEnv::check_open() const {
  if (!venv_) throw InputError("the VecEnv is closed");
}

pyb::tuple PyVecEnv::reset(std::optional<uint64_t> seed) {
  check_open();
  if (seed) {
    // A new seed is a new episode set: the environments start over from its first episodes.
    cfg_.episodes.seed = *seed;
    venv_.reset();
    venv_ = std::make_unique<rl::VecEnv>(setup_->map, setup_->routes, cfg_, B_);
  } else if (!fresh_) {
    for (int b = 0; b < B_; ++b) venv_->env(b).reset_next();
  }
  fresh_ = true;
  std::fill(buf_->truncated.begin(), buf_->truncated.end(), 0);
  venv_->observe(buf_->obs.view());
  return pyb::make_tuple(obs_, pyb::dict());
}

void PyVecEnv::check_actions(const int32_t* a) const {
  // Checked before any environment moves, so that an error leaves every environment where it was.
  const rl::BatchBuffers& o = buf_->obs;
  for (int b = 0; b < B_; ++b)
    for (int s = 0; s < N_; ++s) {
      const size_t k = static_cast<size_t>(b) * N_ + s;
      const int32_t x = a[k];
      if (x < -1 || x >= rl::kActions)
        throw InputError("actions[" + std::to_string(b) + ", " + std::to_string(s) + "] = " + std::to_string(x) +
                         ": an action is -1 (keep) or in [0, " + std::to_string(rl::kActions) + ")");
      if (x >= 0 && o.av_mask[k] > 0 && !(o.action_mask[k * rl::kActions + x] > 0))
        throw InputError("actions[" + std::to_string(b) + ", " + std::to_string(s) + "] = " + std::to_string(x) +
                         " is masked out (action_mask[" + std::to_string(b) + ", " + std::to_string(s) + ", " +
                         std::to_string(x) + "] == 0)");
    }
}

pyb::tuple PyVecEnv::step(const pyb::array& actions) {
  check_open();
  if (actions.ndim() != 2 || actions.shape(0) != B_ || actions.shape(1) != N_) {
    std::string shape;
    for (pyb::ssize_t k = 0; k < actions.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(actions.shape(k));
    throw InputError("actions must have shape [num_envs, N] = [" + std::to_string(B_) + ", " + std::to_string(N_) +
                     "], got [" + shape + "]");
  }
  const char kind = actions.dtype().kind();
  if (kind != 'i' && kind != 'u') throw InputError("actions must be integers, got dtype " + std::string(pyb::str(actions.dtype())));
  // int32 C-contiguous arrays are read in place; others (NumPy's default int64) are converted, B x N ints.
  const auto a = pyb::array_t<int32_t, pyb::array::c_style | pyb::array::forcecast>::ensure(actions);
  check_actions(a.data());
  {
    pyb::gil_scoped_release release;
    if (setup_->options.threads > 0) omp_set_num_threads(setup_->options.threads);
    const rl::BatchView obs = buf_->obs.view(), fin = buf_->final_obs.view();
    venv_->step(a.data(), buf_->rewards.data(), buf_->truncated.data(), obs, &fin);
  }
  fresh_ = false;
  return pyb::make_tuple(obs_, rewards_, terminated_, truncated_, info_);
}

void PyVecEnv::close() {
  // The buffers live on while NumPy views of them do; the environments (the worlds) go now.
  venv_.reset();
}

pyb::array PyVecEnv::agent_ids() {
  check_open();
  for (int b = 0; b < B_; ++b) {
    const rl::Env& e = venv_->env(b);
    for (int s = 0; s < N_; ++s) {
      const int i = e.slot_vehicle(s);
      buf_->agent_ids[static_cast<size_t>(b) * N_ + s] = i < 0 ? -1 : e.world().trip[i];
    }
  }
  return agent_ids_;
}

pyb::dict PyVecEnv::last_episodes() const {
  check_open();
  pyb::list valid, scheduled, released, throughput;
  for (int b = 0; b < B_; ++b) {
    const rl::EpisodeSummary& s = venv_->env(b).last_episode();
    valid.append(s.valid);
    scheduled.append(s.scheduled);
    released.append(s.released);
    throughput.append(s.throughput_pct);
  }
  pyb::dict d;
  d["valid"] = valid;
  d["scheduled"] = scheduled;
  d["released"] = released;
  d["throughput_pct"] = throughput;
  return d;
}

double PyVecEnv::time_s(int b) const {
  check_open();
  if (b < 0 || b >= B_) throw InputError("environment " + std::to_string(b) + " out of range");
  return venv_->env(b).world().time_s;
}

void bind_vec_env(pyb::module_& m) {
  pyb::class_<PyVecEnv>(m, "VecEnv", pyb::dynamic_attr())
      .def(pyb::init([](const pyb::dict& kw) { return std::make_unique<PyVecEnv>(options_from_kwargs(kw)); }),
           pyb::arg("options"))
      .def("reset", &PyVecEnv::reset, pyb::arg("seed") = pyb::none())
      .def("step", &PyVecEnv::step, pyb::arg("actions"))
      .def("close", &PyVecEnv::close)
      .def("agent_ids", &PyVecEnv::agent_ids)
      .def("last_episodes", &PyVecEnv::last_episodes)
      .def("time", &PyVecEnv::time_s, pyb::arg("env") = 0)
      .def_property_readonly("observation", &PyVecEnv::observation)
      .def_property_readonly("num_envs", &PyVecEnv::num_envs)
      .def_property_readonly("C", &PyVecEnv::C)
      .def_property_readonly("N", &PyVecEnv::N)
      .def_property_readonly("map", [](const PyVecEnv& e) { return e.options().map; })
      .def_property_readonly("variant", [](const PyVecEnv& e) { return e.options().variant; });
}

}  // namespace fastsim::py
