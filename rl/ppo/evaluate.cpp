// Evaluation: one environment per episode, in parallel over episodes (each single-threaded).
#include "rl/ppo/evaluate.hpp"

#include <algorithm>
#include <memory>
#include <numeric>

#include "control/meter.hpp"
#include "control/stagger_meter.hpp"
#include "sim/io/fcd_writer.hpp"
#include "rl/ppo/policy.hpp"
#include "rl/replay_tags.hpp"
#include "rl/vec_env.hpp"
#include "sim/common/error.hpp"
#include "sim/common/rng_streams.hpp"

namespace fastsim::rl {

namespace {

// Writes every simulation step of the episode it is attached to as FCD, around the meter's hooks.
class FcdHooks : public StepHooks {
 public:
  FcdHooks(const std::string& path, StepHooks* inner) : fcd_(path), inner_(inner) {}
  void reset() override {
    if (inner_) inner_->reset();
  }
  void before_step(World& w) override {
    step_start_s_ = w.time_s;
    if (inner_) inner_->before_step(w);
  }
  void after_step(const World& w) override {
    if (inner_) inner_->after_step(w);
    fcd_.write_step(w, step_start_s_);
  }
  void finish() { fcd_.finish(); }

 private:
  FcdWriter fcd_;
  StepHooks* inner_;
  double step_start_s_ = 0.0;
};

// Counts the decisions of the activated AVs, in total and per edge of the AV's lane (CVTSC: of the
// movements' virtual signals, per incoming edge).
void count_actions(const Env& env, const std::vector<int32_t>& actions, std::array<long long, kActions>& total,
                   std::map<int, std::array<long long, kActions>>& by_edge) {
  const World& w = env.world();
  if (env.config().virtual_signals) {
    for (size_t m = 0; m < env.movements().size(); ++m)
      if (actions[m] >= 0) {
        ++total[actions[m]];
        ++by_edge[env.movements()[m].from_edge][actions[m]];
      }
    return;
  }
  for (int s = 0; s < env.N(); ++s) {
    const int a = actions[s], i = env.slot_vehicle(s);
    if (a < 0 || i < 0) continue;
    ++total[a];
    ++by_edge[w.net.lanes[w.lane[i]].edge][a];
  }
}

}  // namespace

long long Evaluation::decisions() const { return std::accumulate(action_counts.begin(), action_counts.end(), 0LL); }

Evaluation evaluate(const RlMap& map, const RouteTable& routes, const EnvConfig& base, double demand_vph, int episodes,
                    const PolicyRef& policy, const MeterRef& meter, const AvRuleSpec* rule_spec, EpisodeSplit split,
                    const FcdRequest& fcd, const BreakdownParams& breakdown) {
  EnvConfig cfg = base;
  cfg.split = EpisodeSplit::Eval;
  cfg.eval_condition_vph = demand_vph;
  if (policy.model && rule_spec) throw InputError("evaluation: a policy and an AV rule cannot both drive the AVs");
  cfg.control_avs = policy.model != nullptr || rule_spec != nullptr;
  if (rule_spec) make_av_rule(map, *rule_spec);  // its errors before any episode runs
  const std::vector<double>& levels = map.scenario.demand_levels_vph;
  const int level = static_cast<int>(std::find(levels.begin(), levels.end(), demand_vph) - levels.begin());
  const int max_episodes =
      split == EpisodeSplit::Eval ? cfg.episodes.eval_size : cfg.episodes.train_size / std::max<int>(1, levels.size());
  if (split == EpisodeSplit::Train && level == static_cast<int>(levels.size()))
    throw InputError("training episodes have the map's input rates only; " + std::to_string(demand_vph) +
                     " veh/h is not one of " + map.scenario.name + "'s");
  if (episodes < 1 || episodes > max_episodes)
    throw InputError("the number of " + std::string(split == EpisodeSplit::Eval ? "evaluation" : "training") +
                     " episodes must be within [1, " + std::to_string(max_episodes) + "]");
  if ((!fcd.path.empty() || fcd.replay) && (fcd.episode < 0 || fcd.episode >= episodes))
    throw InputError("--fcd-episode must be within [0, " + std::to_string(episodes - 1) + "]");
  std::vector<std::unique_ptr<Env>> envs;
  std::vector<std::unique_ptr<StepHooks>> meters;
  std::unique_ptr<FcdHooks> fcd_hooks;
  for (int e = 0; e < episodes; ++e) {
    envs.push_back(std::make_unique<Env>(map, routes, cfg, e, episodes));
    if (split == EpisodeSplit::Train)
      envs.back()->reset_to(train_episode(map.scenario, cfg.episodes, level + e * static_cast<int>(levels.size())));
    if (meter.stagger) {
      meters.push_back(std::make_unique<control::StaggerMeter>(map, *meter.stagger, cfg.sim.step_length_s,
                                                              meter.detector_edge, meter.detector_pos_m));
      envs.back()->attach_step_hooks(meters.back().get());
    } else if (meter.params) {
      meters.push_back(
          std::make_unique<control::AlineaMeter>(map, *meter.params, cfg.sim.step_length_s, meter.detector_edge,
                                                meter.detector_pos_m));
      envs.back()->attach_step_hooks(meters.back().get());
    }
    if (!fcd.path.empty() && e == fcd.episode) {
      fcd_hooks = std::make_unique<FcdHooks>(fcd.path, meters.empty() ? nullptr : meters.back().get());
      envs.back()->attach_step_hooks(fcd_hooks.get());
    }
  }
  const bool detects = !map.scenario.bottlenecks.empty();
  std::vector<BreakdownDetector> detectors;
  if (detects)
    for (int e = 0; e < episodes; ++e) detectors.emplace_back(map.net, map.scenario, breakdown);
  std::vector<std::string> errors(episodes);
  std::vector<std::array<long long, kActions>> counts(episodes);
  std::vector<std::map<int, std::array<long long, kActions>>> by_edge(episodes);  // edge index -> counts
#pragma omp parallel for schedule(dynamic, 1)
  for (int e = 0; e < episodes; ++e) {
    try {
      Env& env = *envs[e];
      BatchBuffers obs(1, env.C(), env.N());
      std::vector<int32_t> actions(env.N(), -1);
      nn::SampleCache<float> cache;
      // The episode's own policy stream: the same episode samples the same way at any thread count.
      Rng rng(cfg.episodes.seed, episode_stream(env.episode()) ^ rng_streams::kEvalSamplingXor);
      counts[e].fill(0);
      std::unique_ptr<AvRule> rule = rule_spec ? make_av_rule(map, *rule_spec) : nullptr;
      std::unique_ptr<ReplayTagger> tagger;
      if (fcd.replay && e == fcd.episode) tagger = std::make_unique<ReplayTagger>();
      bool done = false;
      while (!done) {
        if (rule) {
          rule->act(env, actions.data());
          count_actions(env, actions, counts[e], by_edge[e]);
        }
        if (policy.model) {
          env.observe(obs.view().at(0));
          act(*policy.model, policy.params, sample_view(obs.view().at(0), env.C(), env.N()), cache,
              policy.sample ? &rng : nullptr, actions.data());
          count_actions(env, actions, counts[e], by_edge[e]);
        }
        if (tagger) tagger->record(env, actions.data(), *fcd.replay);  // the state and the actions taken on it
        done = env.step(actions.data()).truncated;
        if (detects) detectors[e].observe(env.world(), cfg.decision_interval_s);
      }
      if (tagger) tagger->record(env, nullptr, *fcd.replay);
    } catch (const std::exception& ex) {
      errors[e] = ex.what();
    }
  }
  for (const std::string& err : errors)
    if (!err.empty()) throw InvariantError("evaluation: " + err);
  if (fcd_hooks) fcd_hooks->finish();
  Evaluation out;
  MetricsAccumulator acc;
  for (const auto& env : envs) acc.add(env->world(), cfg.episodes.duration_s);
  out.metrics = acc.result();
  for (int e = 0; e < episodes; ++e) {
    MetricsAccumulator one;
    one.add(envs[e]->world(), cfg.episodes.duration_s);
    EpisodeBreakdown b;
    b.outflow_vph = one.result().outflow_vph;
    if (detects) {
      b.onset_s = detectors[e].first_onset_s();
      b.bottleneck = detectors[e].first_bottleneck();
    }
    out.breakdowns.push_back(b);
  }
  for (int e = 0; e < episodes; ++e) {
    for (int a = 0; a < kActions; ++a) out.action_counts[a] += counts[e][a];
    for (const auto& [edge, c] : by_edge[e]) {
      auto& dst = out.action_counts_by_edge[map.net.edges[edge].id];
      for (int a = 0; a < kActions; ++a) dst[a] += c[a];
    }
  }
  return out;
}

void check_policy_fits_env(const nn::ModelConfig& m, const std::string& path) {
  if (m.features != kFeatures || m.actions != kActions)
    throw InputError(path + ": the policy reads " + std::to_string(m.features) + " features per vehicle and gives " +
                     std::to_string(m.actions) + " actions; the environment has " + std::to_string(kFeatures) +
                     " and " + std::to_string(kActions));
}

EpisodeSummary run_uncontrolled(const RlMap& map, const RouteTable& routes, const EnvConfig& base, const EpisodeId& id) {
  EnvConfig cfg = base;
  cfg.control_avs = false;
  Env env(map, routes, cfg);
  env.reset_to(id);
  std::vector<int32_t> none(env.N(), -1);
  while (!env.step(none.data()).truncated) {
  }
  return summarize_episode(env.world());
}

}  // namespace fastsim::rl
