// Checking the Python options and loading the map they name.
#include "python/src/options.hpp"

#include <cmath>

#include "sim/common/error.hpp"
#include "sim/models/vehicle_type.hpp"
#include "sim/net/scenario.hpp"

namespace fastsim::py {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

}  // namespace

std::shared_ptr<const EnvSetup> make_env_setup(const EnvOptions& o) {
  require(o.num_envs >= 1 && o.num_envs <= 4096, "num_envs must be in [1, 4096], got " + std::to_string(o.num_envs));
  require(std::isfinite(o.av_share) && o.av_share >= 0.0 && o.av_share <= 1.0,
          "av_share must be within [0, 1], got " + std::to_string(o.av_share));
  require(std::isfinite(o.obs_range_m) && o.obs_range_m > 0.0,
          "obs_range must be a finite distance > 0 m, got " + std::to_string(o.obs_range_m));
  require(o.variant == "dvc" || o.variant == "cvc" || o.variant == "cvtsc",
          "variant must be dvc, cvc or cvtsc, got '" + o.variant + "'");
  require(o.threads >= 0, "threads must be >= 0 (0: all cores), got " + std::to_string(o.threads));
  require(std::isfinite(o.demand_vph) && o.demand_vph >= 0.0,
          "demand must be a finite rate >= 0 veh/h, got " + std::to_string(o.demand_vph));
  require(std::isfinite(o.episode_duration_s) && o.episode_duration_s >= 1.0 && o.episode_duration_s <= 86400.0,
          "episode_duration must be in [1, 86400] s, got " + std::to_string(o.episode_duration_s));
  require(o.reward_form == "per_vehicle" || o.reward_form == "paper",
          "reward_form must be per_vehicle or paper, got '" + o.reward_form + "'");
  auto s = std::make_shared<EnvSetup>();
  s->options = o;
  rl::EnvConfig& c = s->cfg;
  c.split = parse_split(o.split);
  c.sim.car_follow = parse_car_follow(o.car_follow);
  c.av_share = o.av_share;
  c.conservative_avs = o.conservative_avs;
  c.obs_range_m = o.obs_range_m;
  c.virtual_signals = o.variant == "cvtsc";
  c.reward_form = o.reward_form == "paper" ? rl::RewardForm::Paper : rl::RewardForm::PerVehicle;
  c.episodes.seed = o.seed;
  c.episodes.duration_s = o.episode_duration_s;
  s->map = rl::load_rl_map(o.map, maps_dir(o.maps_dir));
  s->routes = build_route_table(s->map.net, s->map.scenario);
  if (c.split == EpisodeSplit::Eval) {
    const auto& levels = s->map.scenario.demand_levels_vph;
    c.eval_condition_vph = o.demand_vph > 0.0 ? o.demand_vph : (levels.size() > 1 ? levels[1] : levels.front());
  } else if (o.demand_vph > 0.0) {
    throw InputError("demand is the input rate of the evaluation episodes (split='eval'); training episodes cycle "
                     "through the map's levels");
  }
  return s;
}

}  // namespace fastsim::py
