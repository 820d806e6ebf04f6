// The C++ side of examples/python/bench_vec_env.py: the same environments as a fastsim.VecEnv stepped
// by a plain C++ loop (fastsim-bench's env row) with a recorded sequence of actions, so that Python's
// cost is measured against exactly the same trajectories (the same work), in the same process.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <time.h>

#include <chrono>
#include <string>
#include <vector>

#include "python/src/py_common.hpp"
#include "sim/common/error.hpp"

namespace fastsim::py {
namespace {

using Ints = pyb::array_t<int32_t, pyb::array::c_style | pyb::array::forcecast>;

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// (wall seconds, CPU seconds of the process) of stepping the environments of `kw` with actions [T, B, N] from their first reset,
// writing the observations (and final observations) as fastsim.VecEnv does.
pyb::tuple replay_seconds(const pyb::dict& kw, const Ints& actions) {
  const std::shared_ptr<const EnvSetup> s = make_env_setup(options_from_kwargs(kw));
  rl::VecEnv venv(s->map, s->routes, s->cfg, s->options.num_envs);
  const int B = venv.size(), N = venv.N();
  if (actions.ndim() != 3 || actions.shape(1) != B || actions.shape(2) != N)
    throw InputError("actions must have shape [T, num_envs, N]");
  const int T = static_cast<int>(actions.shape(0));
  rl::BatchBuffers obs(B, venv.C(), N), fin(B, venv.C(), N);
  std::vector<float> rewards(B);
  std::vector<uint8_t> trunc(B);
  const int32_t* a = actions.data();
  double wall = 0.0, cpu = 0.0;
  {
    pyb::gil_scoped_release release;
    if (s->options.threads > 0) omp_set_num_threads(s->options.threads);
    venv.observe(obs.view());
    const rl::BatchView ov = obs.view(), fv = fin.view();
    const double c0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (int t = 0; t < T; ++t) venv.step(a + static_cast<size_t>(t) * B * N, rewards.data(), trunc.data(), ov, &fv);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu = process_cpu_seconds() - c0;
  }
  return pyb::make_tuple(wall, cpu);
}

}  // namespace

void bind_timing(pyb::module_& m) {
  m.def("replay_seconds", &replay_seconds, pyb::arg("options"), pyb::arg("actions"),
        "(wall, process CPU) seconds of a C++ loop stepping the environments of `options` with actions [T, B, N].");
}

}  // namespace fastsim::py
