// PPO training loop.
#include "rl/ppo/trainer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/nn/batch_grad.hpp"
#include "rl/nn/checkpoint.hpp"
#include "rl/nn/ppo_loss.hpp"
#include "rl/ppo/advantages.hpp"
#include "rl/ppo/evaluate.hpp"
#include "rl/ppo/policy.hpp"
#include "rl/ppo/schedule.hpp"
#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"
#include "sim/common/rng_streams.hpp"

namespace fastsim::rl {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The head's weights start at this fraction of their Xavier scale (so that the prior sets the first
// policy); the value head too, so that the first values are near 0 in normalised units instead of
// O(number of vehicles) through the sum pooling.
constexpr double kOutputInitScale = 0.01;
// A minibatch whose per-AV KL from the rollout policy exceeds this multiple of the target stops the
// iteration's updates (as Stable-Baselines3 does).
constexpr double kKlStopFactor = 1.5;

template <class V>
void copy_into(V& dst, size_t at, const typename V::value_type* src, size_t n) {
  std::copy(src, src + n, dst.begin() + static_cast<long>(at * n));
}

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

void ReturnStats::add(const std::vector<double>& x) {
  if (x.empty()) return;
  double m = 0.0, v = 0.0;
  for (double r : x) m += r;
  m /= x.size();
  for (double r : x) v += (r - m) * (r - m);
  v /= x.size();
  // Chan et al.'s parallel combination of (mean, var, count) with the batch's.
  const double n = static_cast<double>(x.size()), total = count + n, delta = m - mean;
  mean += delta * n / total;
  var = (var * count + v * n + delta * delta * count * n / total) / total;
  count = total;
}

Trainer::Trainer(const RlMap& map, const RouteTable& routes, TrainConfig cfg, std::string out_dir, bool resume)
    : map_(map),
      routes_(routes),
      cfg_(validated(std::move(cfg))),
      out_dir_(std::move(out_dir)),
      model_(cfg_.model),
      venv_(
          map, routes,
          [&] {
            EnvConfig e = cfg_.env;
            e.split = EpisodeSplit::Train;
            e.episodes.seed = cfg_.seed;
            return e;
          }(),
          cfg_.envs),
      shuffle_rng_(cfg_.seed, 0x5EED),
      obs_(cfg_.envs, venv_.C(), venv_.N()),
      final_obs_(cfg_.envs, venv_.C(), venv_.N()) {
  if (!cfg_.teacher.rule.name.empty())  // before anything is written: an unknown edge is an InputError
    for (int b = 0; b < cfg_.envs; ++b) teachers_.push_back(make_av_rule(map, cfg_.teacher.rule));
  params_.resize(model_.num_params());
  grads_.resize(model_.num_params());
  model_.init(params_.data(), cfg_.seed);
  init_policy_prior();
  adam_.resize(model_.num_params());
  for (int b = 0; b < cfg_.envs; ++b) policy_rngs_.emplace_back(cfg_.seed, rng_streams::kPolicySamplingBase + static_cast<uint64_t>(b));
  const size_t n = static_cast<size_t>(cfg_.envs) * cfg_.steps, C = venv_.C(), N = venv_.N();
  s_state_mask_.resize(n * C);
  s_features_.resize(n * C * kFeatures);
  s_av_mask_.resize(n * N);
  s_obs_mask_.resize(n * N * C);
  s_action_mask_.resize(n * N * kActions);
  s_av_row_.resize(n * N);
  s_logp_av_.assign(n * N, 0.0);
  s_actions_.resize(n * N);
  for (auto* v : {&s_logp_, &s_value_, &s_reward_, &s_final_value_, &s_adv_, &s_ret_}) v->assign(n, 0.0);
  s_trunc_.assign(n, 0);
  s_num_avs_.assign(n, 0);
  s_num_tokens_.assign(n, 0);
  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  if (ec) throw InputError(out_dir_ + ": cannot create the run directory");
  if (resume) {
    load_checkpoint();
  } else {
    AtomicFile f(out_dir_ + "/run.json");
    nlohmann::json run = to_json(cfg_);
    run["version"] = "0.2.0";
    run["resume_rule"] = "checkpoints are taken where every episode has just ended; --resume continues exactly";
    f.stream() << run.dump(2) << "\n";
    f.commit();
  }
  venv_.observe(obs_.view());
}

void Trainer::init_policy_prior() {
  for (const nn::TensorSpec& t : model_.layout().tensors()) {
    float* p = params_.data() + t.offset;
    if (t.name == "actor.head.W" || t.name == "critic.value.W")
      for (size_t k = 0; k < t.size(); ++k) p[k] *= static_cast<float>(kOutputInitScale);
    if (t.name == "actor.head.b") {
      // P(full speed) = e^b / (e^b + 5) with the other five logits at 0.
      const double q = cfg_.init_full_speed_prob;
      p[kFullSpeedAction] = static_cast<float>(std::log(q * (kActions - 1) / (1.0 - q)));
    }
  }
}

nn::SampleView Trainer::stored(int i) const {
  const size_t C = venv_.C(), N = venv_.N();
  return {s_state_mask_.data() + i * C,
          s_features_.data() + i * C * kFeatures,
          s_av_mask_.data() + i * N,
          s_av_row_.data() + i * N,
          s_obs_mask_.data() + i * N * C,
          s_action_mask_.data() + i * N * kActions,
          static_cast<int>(C),
          static_cast<int>(N)};
}

void Trainer::rollout(IterationLog& log) {
  const int B = cfg_.envs, T = cfg_.steps, C = venv_.C(), N = venv_.N();
  std::vector<float> rewards(B);
  std::vector<uint8_t> trunc(B);
  std::vector<int32_t> actions(static_cast<size_t>(B) * N);
  std::vector<nn::SampleCache<float>> caches(B);
  std::vector<double> step_flops(B, 0.0);
  std::vector<EpisodeId> running(B), finished;
  // The critic predicts normalised returns; GAE works in the returns' own units.
  const double v_shift = cfg_.value_norm ? returns_.mean : 0.0, v_scale = cfg_.value_norm ? returns_.std() : 1.0;
  double reward_sum = 0.0, throughput_sum = 0.0;
  const bool teaching = this->teaching(), teacher_drives = this->teacher_drives();
  log.teacher = teaching;
  int with_avs = 0;
  long long av_decisions = 0, tokens = 0;
  std::array<long long, kActions> counts{};
  const auto rollout_t0 = Clock::now();
  for (int t = 0; t < T; ++t) {
    auto t0 = Clock::now();
#pragma omp parallel for schedule(static)
    for (int b = 0; b < B; ++b) {
      const int i = t * B + b;
      const ObsView o = obs_.view().at(b);
      copy_into(s_state_mask_, i, o.state_mask, C);
      copy_into(s_features_, i, o.features, static_cast<size_t>(C) * kFeatures);
      copy_into(s_av_mask_, i, o.av_mask, N);
      copy_into(s_av_row_, i, o.av_row, N);
      copy_into(s_obs_mask_, i, o.obs_mask, static_cast<size_t>(N) * C);
      copy_into(s_action_mask_, i, o.action_mask, static_cast<size_t>(N) * kActions);
      Decision d = act(model_, params_.data(), stored(i), caches[b], &policy_rngs_[b], &actions[b * N],
                       &s_logp_av_[static_cast<size_t>(i) * N]);
      int32_t* label = &s_actions_[static_cast<size_t>(i) * N];
      std::copy(&actions[b * N], &actions[b * N] + N, label);
      if (teaching) {  // the rule labels (and drives, or the student does); the policy's probabilities of the labels
        teachers_[b]->act(venv_.env(b), label);
        if (teacher_drives) std::copy(label, label + N, &actions[b * N]);
        d.logp = log_prob(caches[b], stored(i), label, &s_logp_av_[static_cast<size_t>(i) * N]);
      }
      s_logp_[i] = d.logp;
      s_value_[i] = v_shift + v_scale * d.value;
      s_num_avs_[i] = d.num_avs;
      s_num_tokens_[i] = static_cast<int>(caches[b].token_row.size());
      step_flops[b] = model_.forward_flops(caches[b]);
    }
    log.timing.act_s += seconds_since(t0);
    t0 = Clock::now();
    for (int b = 0; b < B; ++b) running[b] = venv_.env(b).episode();
    const BatchView fin = final_obs_.view();
    venv_.step(actions.data(), rewards.data(), trunc.data(), obs_.view(), &fin);
    log.timing.sim_s += seconds_since(t0);
    t0 = Clock::now();
#pragma omp parallel for schedule(static)
    for (int b = 0; b < B; ++b) {
      const int i = t * B + b;
      s_reward_[i] = rewards[b];
      s_trunc_[i] = trunc[b];
      s_final_value_[i] = 0.0;
      if (trunc[b] && teaching) teachers_[b]->reset();
      if (trunc[b]) {
        model_.forward(params_.data(), sample_view(fin.at(b), C, N), caches[b]);
        s_final_value_[i] = v_shift + v_scale * caches[b].value;
      }
    }
    log.timing.act_s += seconds_since(t0);
    for (int b = 0; b < B; ++b) {
      const int i = t * B + b;
      reward_sum += rewards[b];
      with_avs += s_num_avs_[i] > 0;
      av_decisions += s_num_avs_[i];
      tokens += s_num_tokens_[i];
      log.timing.forward_flops += step_flops[b];
      for (int k = 0; k < N; ++k)  // the actions that drove
        if (actions[b * N + k] >= 0) ++counts[actions[b * N + k]];
      if (trunc[b] && venv_.env(b).last_episode().valid) {
        throughput_sum += venv_.env(b).last_episode().throughput_pct;
        ++log.episodes_finished;
        finished.push_back(running[b]);
      }
    }
  }
  // Bootstrap from the state after the last step; GAE per environment, cut at truncations (which
  // bootstrap from the final state of their episode instead).
  std::vector<double> boot(B);
  const auto boot_t0 = Clock::now();
#pragma omp parallel for schedule(static)
  for (int b = 0; b < B; ++b) {
    model_.forward(params_.data(), sample_view(obs_.view().at(b), C, N), caches[b]);
    boot[b] = v_shift + v_scale * caches[b].value;
  }
  log.timing.act_s += seconds_since(boot_t0);
  compute_gae({B, T, &s_reward_, &s_value_, &s_trunc_, &s_final_value_, &boot}, cfg_.gamma, cfg_.lambda, s_adv_,
              s_ret_);
  // How much of the returns' variance the rollout's values explained (1: all, 0: no better than the mean).
  {
    double mr = 0.0, md = 0.0;
    for (int i = 0; i < B * T; ++i) {
      mr += s_ret_[i];
      md += s_ret_[i] - s_value_[i];
    }
    mr /= B * T;
    md /= B * T;
    double vr = 0.0, vd = 0.0;
    for (int i = 0; i < B * T; ++i) {
      vr += (s_ret_[i] - mr) * (s_ret_[i] - mr);
      vd += (s_ret_[i] - s_value_[i] - md) * (s_ret_[i] - s_value_[i] - md);
    }
    log.explained_variance = vr > 0 ? 1.0 - vd / vr : 0.0;
  }
  if (cfg_.value_norm) returns_.add(s_ret_);
  normalize_advantages(s_adv_, s_num_avs_);
  log.mean_reward = reward_sum / (B * T);
  log.episode_throughput_pct = log.episodes_finished > 0 ? throughput_sum / log.episodes_finished : -1.0;
  log.decisions_with_avs = static_cast<double>(with_avs) / (B * T);
  log.avs_per_decision = static_cast<double>(av_decisions) / (B * T);
  log.vehicles_per_decision = static_cast<double>(tokens) / (B * T);
  for (int a = 0; a < kActions; ++a)
    log.action_share[a] = av_decisions > 0 ? static_cast<double>(counts[a]) / av_decisions : 0.0;
  env_steps_ += static_cast<long long>(B) * T;
  episodes_total_ += log.episodes_finished;
  log.episodes_total = episodes_total_;
  log.timing.rollout_s = seconds_since(rollout_t0);
  const auto nc_t0 = Clock::now();
  if (cfg_.collapse.on) uncontrolled_reference(finished, log);
  log.timing.nc_reference_s = seconds_since(nc_t0);
}

void Trainer::uncontrolled_reference(const std::vector<EpisodeId>& finished, IterationLog& log) const {
  if (finished.empty()) return;
  EnvConfig e = cfg_.env;
  e.episodes.seed = cfg_.seed;
  std::vector<double> tp(finished.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t k = 0; k < finished.size(); ++k)
    tp[k] = run_uncontrolled(map_, routes_, e, finished[k]).throughput_pct;
  double sum = 0.0;
  for (double x : tp) sum += x;  // fixed order: the same figure at any thread count
  log.nc_throughput_pct = sum / static_cast<double>(tp.size());
}

void Trainer::check_collapse(const IterationLog& log) {
  // Not armed while imitating: the teacher's rounds say nothing of the policy, and a DAgger student is
  // expected to drive badly before it has learnt to leave the states its own mistakes lead to.
  if (!cfg_.collapse.on || log.episodes_finished == 0 || log.teacher) return;
  const double gap = log.nc_throughput_pct - log.episode_throughput_pct;
  bad_rounds_ = gap > cfg_.collapse.margin_pct ? bad_rounds_ + 1 : 0;
  if (bad_rounds_ < cfg_.collapse.patience) return;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "stopped at iteration %d by the collapse guard: for %d rounds of training episodes the policy's "
                "throughput stayed more than %.1f points below no control on the same episodes (last round: "
                "policy %.1f %%, NC %.1f %%)",
                iteration_, bad_rounds_, cfg_.collapse.margin_pct, log.episode_throughput_pct,
                log.nc_throughput_pct);
  collapse_message_ = buf;  // finish_collapsed() adds which policy is kept
}

void Trainer::update(IterationLog& log) {
  const int n = cfg_.envs * cfg_.steps, N = venv_.N();
  const bool per_av = cfg_.ppo.ratio == nn::RatioForm::PerAv;
  const double v_shift = cfg_.value_norm ? returns_.mean : 0.0, v_scale = cfg_.value_norm ? returns_.std() : 1.0;
  std::vector<int> order(n);
  std::vector<nn::PpoTerms> terms(n);
  double pol = 0.0, val = 0.0, ent = 0.0, clipped = 0.0, gnorm = 0.0, kl_last_epoch = 0.0;
  long long counted = 0, av_counted = 0, av_last_epoch = 0;
  int updates = 0;
  bool stop = false;
  const bool teaching = this->teaching();
  const auto update_t0 = Clock::now();
  nn::GradTiming grad_timing;
  nn::AdamConfig adam = cfg_.adam;
  nn::PpoCoefficients ppo = cfg_.ppo;
  adam.lr = linear_schedule(cfg_.adam.lr, cfg_.lr_final, iteration_, cfg_.iterations);
  ppo.entropy_coef = linear_schedule(cfg_.ppo.entropy_coef, cfg_.entropy_coef_final, iteration_, cfg_.iterations);
  log.lr = adam.lr;
  log.entropy_coef = ppo.entropy_coef;
  for (int epoch = 0; epoch < cfg_.epochs && !stop; ++epoch) {
    kl_last_epoch = 0.0;
    av_last_epoch = 0;
    for (int i = 0; i < n; ++i) order[i] = i;
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(shuffle_rng_.uniform() * (i + 1))]);
    for (int mb = 0; mb < cfg_.minibatches && !stop; ++mb) {
      const int begin = mb * n / cfg_.minibatches, end = (mb + 1) * n / cfg_.minibatches;
      const int size = end - begin;
      long long avs = 0;
      for (int k = begin; k < end; ++k) avs += s_num_avs_[order[k]];
      // Per AV: every AV decision weighs the same; joint: every sample does.
      const double policy_scale = per_av ? (avs > 0 ? 1.0 / avs : 0.0) : 1.0 / size;
      const double loss = nn::batch_gradient<float>(
          model_, params_.data(), size, [&](int k) { return stored(order[begin + k]); },
          [&](int k, const nn::SampleCache<float>& c, nn::Mat<float>& dl, float& dv) {
            const int i = order[begin + k];
            const nn::PpoTarget tgt{&s_actions_[static_cast<size_t>(i) * N], s_logp_[i], s_adv_[i],
                                    (s_ret_[i] - v_shift) / v_scale, &s_logp_av_[static_cast<size_t>(i) * N]};
            if (teaching)
              return nn::imitation_loss<float>(c, stored(i), tgt, ppo, kActions, policy_scale, 1.0 / size, &dl, &dv,
                                               &terms[i]);
            return nn::ppo_loss<float>(c, stored(i), tgt, ppo, kActions, policy_scale, 1.0 / size, &dl, &dv,
                                       &terms[i]);
          },
          grads_.data(), &grad_timing);
      double kl_mb = 0.0;
      for (int k = begin; k < end; ++k) {
        const int i = order[k];
        const nn::PpoTerms& t = terms[i];
        val += t.value;
        ++counted;
        kl_mb += t.kl_av;
        if (t.num_avs == 0) continue;
        pol += t.policy;
        ent += t.entropy;
        clipped += t.clipped_avs;
        av_counted += t.num_avs;
      }
      kl_last_epoch += kl_mb;
      av_last_epoch += avs;
      // The policy has moved far enough from the rollout's: no further steps on this batch.
      // (Imitation moves the policy to the teacher's on purpose: no stop.)
      if (!teaching && cfg_.target_kl > 0 && avs > 0 && kl_mb / avs > kKlStopFactor * cfg_.target_kl) {
        stop = true;
        break;
      }
      const auto opt_t0 = Clock::now();
      const double norm = nn::clip_grad_norm(grads_.data(), grads_.size(), cfg_.adam.max_grad_norm);
      if (!std::isfinite(loss) || !std::isfinite(norm)) {
        const bool have = std::filesystem::exists(checkpoint_path());
        throw InputError("training diverged at iteration " + std::to_string(iteration_ + 1) +
                         " (loss or gradient is NaN/Inf); last good checkpoint: " +
                         (have ? checkpoint_path() : std::string("none")));
      }
      nn::adam_update(params_.data(), grads_.data(), grads_.size(), adam_, adam);
      log.timing.optimiser_s += seconds_since(opt_t0);
      gnorm += norm;
      ++updates;
    }
  }
  for (float p : params_)
    if (!std::isfinite(p))
      throw InputError("training diverged at iteration " + std::to_string(iteration_ + 1) + " (NaN/Inf parameters)");
  log.value_loss = counted ? val / counted : 0.0;
  if (av_counted) {
    log.policy_loss = pol / av_counted;
    log.entropy_per_av = ent / av_counted;
    log.clip_fraction = clipped / av_counted;
  }
  log.kl_per_av = av_last_epoch ? kl_last_epoch / av_last_epoch : 0.0;
  log.grad_norm = updates ? gnorm / updates : 0.0;
  log.updates = updates;
  log.timing.update_s = seconds_since(update_t0);
  log.timing.update_forward_thread_s = grad_timing.forward_s;
  log.timing.update_backward_thread_s = grad_timing.backward_s;
}

IterationLog Trainer::iterate() {
  IterationLog log;
  const auto t0 = std::chrono::steady_clock::now();
  rollout(log);
  update(log);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++iteration_;
  log.iteration = iteration_;
  log.env_steps = env_steps_;
  log.env_steps_per_s = cfg_.envs * cfg_.steps / dt;
  wall_before_s_ += dt;
  log.wall_s = wall_before_s_;
  csv_rows_.push_back(csv_row(log));
  check_collapse(log);
  return log;
}

RunOutcome Trainer::run(const std::function<void(const IterationLog&)>& progress, const std::atomic<bool>* stop) {
  while (iteration_ < cfg_.iterations) {
    const IterationLog log = iterate();
    write_csv();
    if (selecting_student()) select_student();
    if (iteration_ % cfg_.checkpoint_every == 0) {
      // A checkpoint whose last round of episodes was within the margin is also kept as the good one
      // (a PPO round: the guard judges only the policy's own rounds).
      if (cfg_.collapse.on && bad_rounds_ == 0 && !log.teacher) {
        good_iteration_ = iteration_;
        save_checkpoint(good_checkpoint_path());
      }
      save_checkpoint(checkpoint_path());
    }
    if (progress) progress(log);
    if (!collapse_message_.empty()) {
      finish_collapsed();
      collapse_message_ += " (--collapse-guard off trains on regardless)";
      return RunOutcome::Collapsed;
    }
    if (stop && stop->load()) {
      save_policy(params_.data(), params_.size(), iteration_);
      return RunOutcome::Stopped;
    }
  }
  save_policy(params_.data(), params_.size(), iteration_);
  return RunOutcome::Done;
}

void Trainer::write_csv() const {
  AtomicFile f(out_dir_ + "/train.csv");
  f.stream() << kTrainCsvHeader << "\n";
  for (const std::string& r : csv_rows_) f.stream() << r << "\n";
  f.commit();
}

void Trainer::save_checkpoint(const std::string& path) const {
  for (int b = 0; b < cfg_.envs; ++b)
    if (venv_.env(b).world().time_s != 0.0)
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
  state["shuffle_rng"] = rng_json(shuffle_rng_);
  state["return_stats"] = {returns_.mean, returns_.var, returns_.count};
  state["episodes_total"] = episodes_total_;
  state["collapse"] = {{"bad_rounds", bad_rounds_}, {"good_iteration", good_iteration_}};
  state["student_selection"] = {
      {"best_iteration", best_student_iteration_}, {"best_gain_pts", best_student_gain_pts_}, {"rows", selection_rows_}};
  nlohmann::json envs = nlohmann::json::array();
  for (int b = 0; b < cfg_.envs; ++b)
    envs.push_back({{"cursor", venv_.env(b).episode_cursor()}, {"rng", rng_json(policy_rngs_[b])}});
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
    rng_from_json(shuffle_rng_, state.at("shuffle_rng"));
    const auto& rs = state.at("return_stats");
    returns_ = {rs.at(0).get<double>(), rs.at(1).get<double>(), rs.at(2).get<double>()};
    episodes_total_ = json_integer<long long>(state.at("episodes_total"), path + ": episodes_total");
    bad_rounds_ = json_integer<int>(state.at("collapse").at("bad_rounds"), path + ": bad_rounds");
    good_iteration_ = json_integer<int>(state.at("collapse").at("good_iteration"), path + ": good_iteration");
    if (state.contains("student_selection")) {  // checkpoints from before the selection have none
      const auto& sel = state.at("student_selection");
      best_student_iteration_ = json_integer<int>(sel.at("best_iteration"), path + ": best_iteration");
      best_student_gain_pts_ = sel.at("best_gain_pts").get<double>();
      selection_rows_ = sel.at("rows").get<std::vector<std::string>>();
    }
    const auto& envs = state.at("envs");
    if (static_cast<int>(envs.size()) != cfg_.envs) throw InputError(path + ": environment count mismatch");
    for (int b = 0; b < cfg_.envs; ++b) {
      // The checkpoint was taken right after every env started its next episode: start it again.
      venv_.env(b).set_episode_cursor(json_integer<int>(envs[b].at("cursor"), path + ": cursor") - 1);
      venv_.env(b).reset_next();
      rng_from_json(policy_rngs_[b], envs[b].at("rng"));
    }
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
