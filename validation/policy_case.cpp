#include "validation/policy_case.hpp"

#include <cmath>

#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"
#include "sim/models/vehicle_type.hpp"

namespace fastsim::validation {

rl::EnvConfig policy_env_config(const rl::LoadedPolicy& policy, const CaseSpec& c) {
  rl::EnvConfig cfg = policy.run.env;
  cfg.av_share = c.av_share;
  cfg.conservative_avs = c.conservative_avs;
  cfg.episodes.seed = c.seed;
  cfg.episodes.duration_s = c.duration_s;
  cfg.sim.step_length_s = c.step_length_s;
  cfg.sim.car_follow = parse_car_follow(c.car_follow);
  cfg.sim.sigma = c.sigma;
  cfg.control_avs = true;
  cfg.split = EpisodeSplit::Eval;
  cfg.eval_condition_vph = c.demand_vph;
  if (std::fabs(cfg.decision_interval_s - c.step_length_s) > 1e-9)
    throw InputError(c.checkpoint + ": the policy decides every " + std::to_string(cfg.decision_interval_s) +
                     " s; validation runs it once per simulation step (--step-length " +
                     std::to_string(c.step_length_s) + ")");
  return cfg;
}

void TensorTrace::add(double time_s, const rl::ObsView& o, int C, int N) {
  if (static_cast<int>(steps_.size()) >= max_) return;
  auto arr = [](const auto* p, int n) { return nlohmann::json(std::vector<double>(p, p + n)); };
  steps_.push_back({{"time_s", time_s},
                    {"state_mask", arr(o.state_mask, C)},
                    {"features", arr(o.features, C * rl::kFeatures)},
                    {"av_mask", arr(o.av_mask, N)},
                    {"av_row", arr(o.av_row, N)},
                    {"obs_mask", arr(o.obs_mask, N * C)},
                    {"action_mask", arr(o.action_mask, N * rl::kActions)}});
}

void TensorTrace::write(const std::string& path) const {
  if (steps_.empty()) return;
  AtomicFile f(path);
  f.stream() << steps_.dump() << '\n';
  f.commit();
}

void count_decisions(const int32_t* actions, int n, std::array<long long, 6>& counts) {
  static_assert(rl::kActions == 6, "CaseResult::action_counts holds one count per action");
  for (int s = 0; s < n; ++s)
    if (actions[s] >= 0) ++counts[actions[s]];
}

}  // namespace fastsim::validation
