// fastsim-soak: a long random run with every invariant checked after every simulation step (SPEC §12).
// Each episode draws a map, a car-following model, a step length, an input rate (from half the map's
// lowest to 1.2x its highest), an AV share (0-100 %), conservative AVs or not, and drives the activated
// AVs with random allowed actions (speed caps and lane-change requests, as a policy would issue them).
// Reports the vehicle-steps run, the invariant violations found, and the resident memory early and at
// the end (a leak shows as growth). Exit status 1 if any violation was found.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "examples/cli_common.hpp"
#include "rl/env.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/step/phases.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "sim/common/rng_streams.hpp"

using namespace fastsim;

namespace {

constexpr double kSpeedTol = 1e-9;  // speeds are compared with the limit they were computed from
constexpr int kMaxMessages = 5;     // violations reported in full

// Resident set size of this process, kB (/proc/self/status), or -1 where not available.
long rss_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::string(key).size()));
  return -1;
}

// The invariants of SPEC §12 after every simulation step; the first broken one is kept per step.
struct InvariantHooks : StepHooks {
  long long violations = 0;
  std::vector<std::string> messages;
  std::string context;
  void note(const std::string& what) {
    ++violations;
    if (static_cast<int>(messages.size()) < kMaxMessages) messages.push_back(context + ": " + what);
  }
  void after_step(const World& w) override {
    try {
      check_conservation(w);
    } catch (const std::exception& e) {
      note(e.what());
    }
    if (count_overlaps(w) != 0) note("overlapping vehicles at t = " + std::to_string(w.time_s));
    if (w.stats.collisions != 0 || w.stats.dead_end_overruns != 0)
      note("collision or dead-end overrun at t = " + std::to_string(w.time_s));
    for (int i = 0; i < w.capacity; ++i) {
      if (!w.alive[i]) continue;
      const double limit = w.net.lanes[w.lane[i]].speed_mps * w.speed_factor[i];
      if (!(w.speed_mps[i] >= 0.0 && w.speed_mps[i] <= limit + kSpeedTol)) {
        note("speed " + std::to_string(w.speed_mps[i]) + " m/s outside [0, " + std::to_string(limit) + "] at t = " +
             std::to_string(w.time_s));
        break;
      }
    }
  }
};

struct Totals {
  long long vehicle_steps = 0, episodes = 0, violations = 0;
  std::vector<std::string> messages;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Soak test: random episodes on every map (both car-following models, random step length, input rate, AV "
      "share, conservative AVs, random AV speed caps and lane changes) with every invariant checked after every "
      "step: no overlap, vehicles conserved, speeds within [0, limit], no collision or dead-end overrun. Prints "
      "the vehicle-steps run, the violations and the resident memory early and at the end; exit status 1 on any "
      "violation."};
  app.name("fastsim-soak");
  double target = 1e9;
  uint64_t seed = 1;
  int threads = 0;
  bool json = false;
  std::string dir;
  app.add_option("--vehicle-steps", target, "Vehicle-steps to run (stops after the episode that reaches it)")
      ->check(number_within(1, 1e13))
      ->capture_default_str();
  app.add_option("--seed", seed, "Random seed of the episode draws")->check(seed_number())->capture_default_str();
  app.add_option("--threads", threads, "OpenMP threads (0 = all cores)")->check(thread_count());
  app.add_flag("--json", json, "Print one JSON object");
  app.add_option("--maps-dir", dir, "Directory holding the maps");
  return run_cli(app, argc, argv, [&]() {
    if (threads > 0) omp_set_num_threads(threads);
    const std::string root = maps_dir(dir);
    std::vector<std::unique_ptr<rl::RlMap>> maps;
    std::vector<std::unique_ptr<RouteTable>> routes;
    for (const std::string& name : available_maps(root)) {
      maps.push_back(std::make_unique<rl::RlMap>(rl::load_rl_map(name, root)));
      routes.push_back(std::make_unique<RouteTable>(build_route_table(maps.back()->net, maps.back()->scenario)));
    }
    if (maps.empty()) throw InputError("no maps found in " + root);
    const double step_lengths[] = {1.0, 0.5, 0.25, 0.1};
    Totals total;
    std::mutex mu;
    long rss_early_kb = -1;
    long long next_episode = 0;
    bool done = false;
#pragma omp parallel
    {
      while (true) {
        long long k;
        {
          std::lock_guard<std::mutex> lock(mu);
          if (done) break;
          k = next_episode++;
        }
        // Episode k's draws depend only on (seed, k): a violation is reproducible from its message.
        Rng rng(seed, rng_streams::kSoakBase + static_cast<uint64_t>(k));
        const int m = static_cast<int>(rng.uniform() * maps.size());
        const rl::RlMap& map = *maps[m];
        const auto& levels = map.scenario.demand_levels_vph;
        const double lo = 0.5 * *std::min_element(levels.begin(), levels.end());
        const double hi = 1.2 * *std::max_element(levels.begin(), levels.end());
        rl::EnvConfig cfg;
        cfg.sim.car_follow = rng.uniform() < 0.5 ? CarFollowModel::Krauss : CarFollowModel::Idm;
        cfg.sim.step_length_s = step_lengths[static_cast<int>(rng.uniform() * 4)];
        cfg.av_share = rng.uniform() < 0.2 ? 0.0 : rng.uniform();
        cfg.conservative_avs = rng.uniform() < 0.3;
        cfg.control_avs = cfg.av_share > 0.0;
        cfg.split = EpisodeSplit::Eval;
        cfg.episodes.seed = seed + static_cast<uint64_t>(k);
        const double demand = lo + (hi - lo) * rng.uniform();
        cfg.eval_condition_vph = demand;
        rl::Env env(map, *routes[m], cfg);
        InvariantHooks hooks;
        char ctx[256];
        std::snprintf(ctx, sizeof ctx, "episode %lld (%s, %s, step %.2f s, %.0f veh/h, %.0f %% AVs%s)", k,
                      map.scenario.name.c_str(), cfg.sim.car_follow == CarFollowModel::Krauss ? "krauss" : "idm",
                      cfg.sim.step_length_s, demand, 100.0 * cfg.av_share,
                      cfg.conservative_avs ? ", conservative" : "");
        hooks.context = ctx;
        env.attach_step_hooks(&hooks);
        env.reset_to(eval_episode(cfg.episodes, demand, 0));
        const int C = env.C(), N = env.N();
        std::vector<float> state_mask(C), features(static_cast<size_t>(C) * rl::kFeatures), av_mask(N),
            obs_mask(static_cast<size_t>(N) * C), action_mask(static_cast<size_t>(N) * rl::kActions);
        std::vector<int32_t> av_row(N), actions(N);
        const rl::ObsView view{state_mask.data(), features.data(), av_mask.data(),
                               av_row.data(),     obs_mask.data(), action_mask.data()};
        // A random policy that mostly holds its last command, as a trained one does between decisions.
        const double change_prob = rng.uniform();
        try {
          for (bool end = false; !end;) {
            env.observe(view);
            for (int s = 0; s < N; ++s) {
              actions[s] = -1;
              if (!(av_mask[s] > 0) || rng.uniform() > change_prob) continue;
              int allowed[rl::kActions], n = 0;
              for (int a = 0; a < rl::kActions; ++a)
                if (action_mask[s * rl::kActions + a] > 0) allowed[n++] = a;
              if (n > 0) actions[s] = allowed[static_cast<int>(rng.uniform() * n)];
            }
            end = env.step(actions.data()).truncated;
          }
        } catch (const std::exception& e) {
          hooks.note(std::string("exception: ") + e.what());
        }
        std::lock_guard<std::mutex> lock(mu);
        total.vehicle_steps += env.world().stats.vehicle_steps;
        ++total.episodes;
        total.violations += hooks.violations;
        for (const std::string& msg : hooks.messages)
          if (static_cast<int>(total.messages.size()) < kMaxMessages) total.messages.push_back(msg);
        if (rss_early_kb < 0 && total.vehicle_steps >= target / 20) rss_early_kb = rss_kb("VmRSS:");
        if (total.vehicle_steps >= target) done = true;
      }
    }
    const long rss_end_kb = rss_kb("VmRSS:"), peak_kb = rss_kb("VmHWM:");
    if (json) {
      nlohmann::json j = {{"vehicle_steps", total.vehicle_steps}, {"episodes", total.episodes},
                          {"violations", total.violations},       {"messages", total.messages},
                          {"rss_early_kb", rss_early_kb},         {"rss_end_kb", rss_end_kb},
                          {"peak_rss_kb", peak_kb},               {"seed", seed}};
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("fastsim-soak: %lld vehicle-steps in %lld episodes (seed %llu), %lld invariant violations\n",
                  total.vehicle_steps, total.episodes, static_cast<unsigned long long>(seed), total.violations);
      for (const std::string& msg : total.messages) std::printf("  %s\n", msg.c_str());
      std::printf("resident memory: %ld kB after 5 %% of the run, %ld kB at the end (peak %ld kB)\n", rss_early_kb,
                  rss_end_kb, peak_kb);
    }
    return total.violations == 0 ? 0 : 1;
  });
}
