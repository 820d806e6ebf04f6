// fastsim-bench: speed of the simulator (SPEC §11). Vehicle-steps per second per map at the map's
// highest (congested) input, with one thread and with all threads stepping many environments, after
// checking that the timed run is correct (no collisions, no dead-end overruns, vehicles conserved).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "examples/cli_common.hpp"
#include "sim/episode.hpp"
#include "sim/error.hpp"
#include "sim/route_table.hpp"
#include "sim/scenario.hpp"
#include "sim/step.hpp"

using namespace fastsim;

namespace {

struct BenchRow {
  std::string map;
  double demand_vph = 0.0;
  int threads = 1;
  int envs = 0;
  long long vehicle_steps = 0;
  double wall_s = 0.0;
  double vehicle_steps_per_s = 0.0;
  double mean_vehicles = 0.0;
};

BenchRow bench_map(const Map& map, const RouteTable& routes, int threads, int envs, double duration_s, uint64_t seed) {
  BenchRow row;
  row.map = map.scenario.name;
  row.demand_vph = *std::max_element(map.scenario.demand_levels_vph.begin(), map.scenario.demand_levels_vph.end());
  row.threads = threads;
  row.envs = envs;
  std::vector<std::unique_ptr<World>> worlds;
  for (int e = 0; e < envs; ++e) {
    worlds.push_back(std::make_unique<World>(map.net, map.scenario, routes));
    EpisodeSpec spec;
    spec.demand.demand_vph = row.demand_vph;
    spec.demand.duration_s = duration_s;
    spec.demand.av_share = 0.2;
    spec.seed = seed;
    spec.episode = e;
    start_episode(*worlds[e], spec);  // trips drawn before the clock starts
  }
  omp_set_num_threads(threads);
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic, 1)
  for (int e = 0; e < envs; ++e) run_until(*worlds[e], duration_s);
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& w : worlds) {
    if (w->stats.collisions != 0 || w->stats.dead_end_overruns != 0)
      throw InvariantError("benchmark run of " + row.map + " is not correct: " + std::to_string(w->stats.collisions) +
                           " collisions, " + std::to_string(w->stats.dead_end_overruns) + " dead-end overruns");
    check_conservation(*w);
    row.vehicle_steps += w->stats.vehicle_steps;
  }
  row.vehicle_steps_per_s = row.vehicle_steps / row.wall_s;
  row.mean_vehicles = static_cast<double>(row.vehicle_steps) / (envs * duration_s / worlds[0]->cfg.step_length_s);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Simulator speed: vehicle-steps per second per map at its highest input, with one thread and\n"
      "with all threads (environments stepped in parallel with OpenMP). Each timed run is checked\n"
      "for collisions, dead-end overruns and vehicle conservation first.",
      "fastsim-bench"};
  std::vector<std::string> maps;
  int envs = 8;
  double duration_s = 1200.0;
  uint64_t seed = 1;
  bool json = false;
  std::string dir;
  app.add_option("--maps", maps, "Maps to measure (default: every map in the maps directory)");
  app.add_option("--envs", envs, "Environments per measurement")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--duration", duration_s, "Simulated seconds per environment")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", seed, "Random seed of the episodes")->capture_default_str();
  app.add_flag("--json", json, "Print one JSON array of rows (keys: map, threads, vehicle_steps_per_s, ...)");
  app.add_option("--maps-dir", dir, "Directory holding the maps");
  return run_cli(app, argc, argv, [&]() {
    const std::string root = maps_dir(dir);
    if (maps.empty()) maps = available_maps(root);
    if (maps.empty()) throw InputError("no maps found in " + root);
    const int all = omp_get_num_procs();
    std::vector<BenchRow> rows;
    for (const std::string& name : maps) {
      const Map map = load_map(name, root);
      const RouteTable routes = build_route_table(map.net, map.scenario);
      std::vector<int> thread_counts = {1};
      if (all > 1) thread_counts.push_back(all);
      for (int threads : thread_counts) {
        rows.push_back(bench_map(map, routes, threads, envs, duration_s, seed));
        if (!json) {
          const BenchRow& r = rows.back();
          std::printf("%-10s %6.0f veh/h  threads %d  envs %d  mean %.0f vehicles  %.3f s  %.2f M vehicle-steps/s\n",
                      r.map.c_str(), r.demand_vph, r.threads, r.envs, r.mean_vehicles, r.wall_s,
                      r.vehicle_steps_per_s / 1e6);
        }
      }
    }
    if (json) {
      nlohmann::json out = nlohmann::json::array();
      for (const BenchRow& r : rows)
        out.push_back({{"map", r.map},
                       {"demand_vph", r.demand_vph},
                       {"threads", r.threads},
                       {"envs", r.envs},
                       {"vehicle_steps", r.vehicle_steps},
                       {"wall_s", r.wall_s},
                       {"mean_vehicles", r.mean_vehicles},
                       {"vehicle_steps_per_s", r.vehicle_steps_per_s},
                       {"car_follow_model", "idm"}});
      std::printf("%s\n", out.dump(2).c_str());
    }
    return 0;
  });
}
