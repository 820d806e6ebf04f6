// The environment step allocates nothing: global operator new is counted while stepping.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "rl/vec_env.hpp"
#include "tests/test_helpers.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// AddressSanitizer owns operator new in its builds; the count runs in the plain build. GCC says
// __SANITIZE_ADDRESS__, clang 14 only __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FASTSIM_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(FASTSIM_UNDER_ASAN)
#define FASTSIM_COUNT_ALLOCATIONS 0
#else
#define FASTSIM_COUNT_ALLOCATIONS 1
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

using namespace fastsim;
using namespace fastsim::rl;

TEST_CASE("stepping vectorised environments allocates nothing", "[property][env]") {
  if (!FASTSIM_COUNT_ALLOCATIONS) {
    WARN("allocation counting is off under AddressSanitizer (it is checked in the plain build)");
    return;
  }
  for (const char* map : {"lane_drop", "on_ramp"}) {
    EnvConfig cfg;
    cfg.split = EpisodeSplit::Eval;
    cfg.eval_condition_vph = test::loaded_map(map).map.scenario.demand_levels_vph.back();
    VecEnv venv(test::loaded_map(map).map, test::loaded_map(map).routes, cfg, 2);
    BatchBuffers obs(2, venv.C(), venv.N());
    std::vector<int32_t> actions(2 * venv.N(), -1);
    std::vector<float> rewards(2);
    std::vector<uint8_t> trunc(2);
    for (int t = 0; t < 300; ++t) venv.step(actions.data(), rewards.data(), trunc.data(), obs.view());  // warm up
    g_allocations = 0;
    g_counting = true;
    for (int t = 0; t < 300; ++t) {
      for (int k = 0; k < 2 * venv.N(); ++k) actions[k] = obs.av_mask[k] > 0 ? kFirstSpeedAction + (t + k) % 4 : -1;
      venv.step(actions.data(), rewards.data(), trunc.data(), obs.view());
    }
    g_counting = false;
    INFO(map);
    CHECK(g_allocations == 0);
  }
}
