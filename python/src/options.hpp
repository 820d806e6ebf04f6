// The keyword options of the Python constructors (VecEnv, Env, parallel_env, the reference rollout)
// turned into one environment set-up: the loaded map, its route table and the EnvConfig. Every value is
// checked here so that a bad option raises ValueError naming it before anything is built.
#pragma once
#include <memory>
#include <string>

#include "rl/env_config.hpp"
#include "rl/rl_scenario.hpp"
#include "sim/net/route_table.hpp"

namespace fastsim::py {

struct EnvOptions {
  std::string map = "lane_drop";
  int num_envs = 8;
  double av_share = 0.2;
  double obs_range_m = 100.0;
  std::string variant = "dvc";  // dvc, cvc (the same environment) or cvtsc (virtual signals)
  std::string split = "train";
  uint64_t seed = 1;
  std::string car_follow = "krauss";
  int threads = 0;             // OpenMP threads stepping the environments (0: all cores)
  double demand_vph = 0.0;     // split eval: the evaluation episodes' input rate (0: the map's second level)
  double episode_duration_s = 1200.0;
  bool conservative_avs = false;
  std::string reward_form = "per_vehicle";
  std::string maps_dir;        // "" : $FASTSIM_MAPS_DIR or the source tree's maps/
};

// What environments are built from. The VecEnv holds const& to map and routes: shared_ptr keeps them
// alive as long as any environment needs them.
struct EnvSetup {
  EnvOptions options;
  rl::RlMap map;
  RouteTable routes;
  rl::EnvConfig cfg;
};

// Throws InputError naming the option (a bad map name, a share outside [0, 1], ...).
std::shared_ptr<const EnvSetup> make_env_setup(const EnvOptions& o);

}  // namespace fastsim::py
