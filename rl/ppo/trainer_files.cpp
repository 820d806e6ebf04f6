// The run's files: train.csv, checkpoints that resume the run exactly (parameters, Adam, RNGs, episode
// cursors, logs, guard and selection state) and policy files.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "rl/nn/checkpoint.hpp"
#include "rl/ppo/decision_diagnostics.hpp"
#include "rl/ppo/trainer.hpp"
#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"

namespace fastsim::rl {
namespace {

nlohmann::json rng_json(const Rng& r) {
  uint64_t s[4];
  r.get_state(s);
  return nlohmann::json::array({s[0], s[1], s[2], s[3]});
}

void rng_from_json(Rng& r, const nlohmann::json& j) {
  uint64_t s[4];
  for (int i = 0; i < 4; ++i) s[i] = json_integer<uint64_t>(j.at(i), "random generator state");
  r.set_state(s);
}

}  // namespace

void Trainer::write_csv() const {
  AtomicFile f(out_dir_ + "/train.csv");
  f.stream() << kTrainCsvHeader << "\n";
  for (const std::string& r : csv_rows_) f.stream() << r << "\n";
  f.commit();
  AtomicFile d(out_dir_ + "/diagnostics.csv");
  d.stream() << kDiagnosticsCsvHeader << "\n";
  for (const std::string& r : diag_rows_) d.stream() << r << "\n";
  d.commit();
}

void Trainer::save_checkpoint(const std::string& path) const {
  for (int b = 0; b < cfg_.envs; ++b)
    if (!cfg_.stagger_starts && venv_.env(b).world().time_s != 0.0)
      throw InvariantError("checkpoint taken while an episode is running (steps x checkpoint_every misaligned)");
  nn::Checkpoint c;
  c.model = cfg_.model;
  c.tensors = model_.layout().tensors();
  c.params.assign(params_.begin(), params_.end());
  c.adam = adam_;
  nlohmann::json state;
  state["run"] = to_json(cfg_);
  state["iteration"] = iteration_;
  state["env_steps"] = env_steps_;
  state["wall_s"] = wall_before_s_;
  state["csv_rows"] = csv_rows_;
  state["diagnostics_rows"] = diag_rows_;
  state["shuffle_rng"] = rng_json(shuffle_rng_);
  state["return_stats"] = {returns_.mean, returns_.var, returns_.count};
  state["episodes_total"] = episodes_total_;
  state["kl_coef"] = kl_coef_;
  state["collapse"] = {{"bad_rounds", bad_rounds_},
                       {"good_iteration", good_iteration_},
                       {"pool", {guard_pool_.policy_sum, guard_pool_.nc_sum, guard_pool_.episodes}}};
  state["student_selection"] = {
      {"best_iteration", best_student_iteration_}, {"best_gain_pts", best_student_gain_pts_}, {"rows", selection_rows_}};
  nlohmann::json envs = nlohmann::json::array();
  for (int b = 0; b < cfg_.envs; ++b) {
    nlohmann::json e = {{"cursor", venv_.env(b).episode_cursor()}, {"rng", rng_json(policy_rngs_[b])}};
    if (cfg_.stagger_starts) {  // inside an episode: its actions so far, and each slot's last decision
      const size_t N = venv_.N(), at = static_cast<size_t>(b) * N;
      e["replay"] = replay_[b].text();
      e["prev_action"] = std::vector<int32_t>(prev_action_.begin() + at, prev_action_.begin() + at + N);
      e["prev_trip"] = std::vector<int32_t>(prev_trip_.begin() + at, prev_trip_.begin() + at + N);
    }
    envs.push_back(e);
  }
  state["envs"] = envs;
  const std::string text = state.dump();
  c.extra.assign(text.begin(), text.end());
  nn::save_checkpoint(path, c);
}

void Trainer::load_checkpoint() {
  const std::string path = checkpoint_path();
  const nn::Checkpoint c = nn::load_checkpoint(path);
  nn::check_matches(c, path, cfg_.model, model_.layout());
  nlohmann::json state;
  try {
    state = nlohmann::json::parse(std::string(c.extra.begin(), c.extra.end()));
    const TrainConfig saved = train_config_from_json(state.at("run"), path);
    if (saved.envs != cfg_.envs || saved.steps != cfg_.steps || saved.seed != cfg_.seed || saved.map != cfg_.map)
      throw InputError(path + ": the checkpoint belongs to a run with other envs / steps / seed / map");
    params_.assign(c.params.begin(), c.params.end());
    adam_ = c.adam;
    iteration_ = json_integer<int>(state.at("iteration"), path + ": iteration");
    env_steps_ = json_integer<long long>(state.at("env_steps"), path + ": env_steps");
    wall_before_s_ = state.at("wall_s").get<double>();
    csv_rows_ = state.at("csv_rows").get<std::vector<std::string>>();
    // Rows of a run from before the KL penalty's columns: none (0, 0), so that train.csv stays rectangular.
    const auto fields = [](const std::string& row) { return std::count(row.begin(), row.end(), ',') + 1; };
    const std::string header = kTrainCsvHeader;
    for (std::string& row : csv_rows_)
      if (fields(row) + 2 == fields(header)) row += ",0,0";
    if (state.contains("diagnostics_rows"))  // checkpoints from before the diagnostics have none
      diag_rows_ = state.at("diagnostics_rows").get<std::vector<std::string>>();
    rng_from_json(shuffle_rng_, state.at("shuffle_rng"));
    const auto& rs = state.at("return_stats");
    returns_ = {rs.at(0).get<double>(), rs.at(1).get<double>(), rs.at(2).get<double>()};
    episodes_total_ = json_integer<long long>(state.at("episodes_total"), path + ": episodes_total");
    if (state.contains("kl_coef")) kl_coef_ = state.at("kl_coef").get<double>();  // runs from before it: none
    bad_rounds_ = json_integer<int>(state.at("collapse").at("bad_rounds"), path + ": bad_rounds");
    good_iteration_ = json_integer<int>(state.at("collapse").at("good_iteration"), path + ": good_iteration");
    if (state.at("collapse").contains("pool")) {  // checkpoints from before staggered starts: none
      const auto& pool = state.at("collapse").at("pool");
      guard_pool_ = {pool.at(0).get<double>(), pool.at(1).get<double>(), json_integer<int>(pool.at(2), path + ": pool")};
    }
    if (state.contains("student_selection")) {  // checkpoints from before the selection have none
      const auto& sel = state.at("student_selection");
      best_student_iteration_ = json_integer<int>(sel.at("best_iteration"), path + ": best_iteration");
      best_student_gain_pts_ = sel.at("best_gain_pts").get<double>();
      selection_rows_ = sel.at("rows").get<std::vector<std::string>>();
    }
    const auto& envs = state.at("envs");
    if (static_cast<int>(envs.size()) != cfg_.envs) throw InputError(path + ": environment count mismatch");
    std::vector<EpisodeReplay> logs(cfg_.envs, EpisodeReplay(venv_.N()));
    for (int b = 0; b < cfg_.envs; ++b) {
      // The checkpoint was taken right after every env started its next episode: start it again.
      venv_.env(b).set_episode_cursor(json_integer<int>(envs[b].at("cursor"), path + ": cursor") - 1);
      venv_.env(b).reset_next();
      rng_from_json(policy_rngs_[b], envs[b].at("rng"));
      if (cfg_.stagger_starts) {  // ... and taken inside it: its actions are applied again (below)
        logs[b].set_text(envs[b].at("replay").get<std::string>(), path);
        const auto prev = envs[b].at("prev_action").get<std::vector<int32_t>>();
        const auto trip = envs[b].at("prev_trip").get<std::vector<int32_t>>();
        if (prev.size() != static_cast<size_t>(venv_.N()) || trip.size() != prev.size())
          throw InputError(path + ": an environment's last decisions do not have " + std::to_string(venv_.N()) + " slots");
        std::copy(prev.begin(), prev.end(), prev_action_.begin() + static_cast<long>(b) * venv_.N());
        std::copy(trip.begin(), trip.end(), prev_trip_.begin() + static_cast<long>(b) * venv_.N());
      }
    }
    for_each_env([&](int b) {
      std::vector<int32_t> actions(venv_.N());
      for (int t = 0; t < logs[b].steps(); ++t) {
        logs[b].actions(t, actions.data());
        replay_step(b, actions.data());
      }
    });
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed trainer state: " + e.what());
  }
  if (adam_.m.size() != params_.size()) throw InputError(path + ": checkpoint has no optimiser state");
}

void Trainer::save_params(const std::string& path, const float* params, size_t n, int iteration) const {
  nn::Checkpoint c;
  c.model = cfg_.model;
  c.tensors = model_.layout().tensors();
  c.params.assign(params, params + n);
  nlohmann::json info;
  info["run"] = to_json(cfg_);
  info["iteration"] = iteration;
  info["return_stats"] = {returns_.mean, returns_.var, returns_.count};
  const std::string text = info.dump();
  c.extra.assign(text.begin(), text.end());
  nn::save_checkpoint(path, c);
}


}  // namespace fastsim::rl
