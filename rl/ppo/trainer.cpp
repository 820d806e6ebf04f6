// PPO training loop: the run, its iterations and the update (the rollout in trainer_rollout.cpp, the
// checkpoints and logs in trainer_files.cpp, the student selection in trainer_selection.cpp).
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
#include "sim/common/wall_clock.hpp"

namespace fastsim::rl {
namespace {

using Clock = WallClock;

// The head's weights start at this fraction of their Xavier scale (so that the prior sets the first
// policy); the value head too, so that the first values are near 0 in normalised units instead of
// O(number of vehicles) through the sum pooling.
constexpr double kOutputInitScale = 0.01;
// A minibatch whose per-AV KL from the rollout policy exceeds this multiple of the target stops the
// iteration's updates (as Stable-Baselines3 does).
constexpr double kKlStopFactor = 1.5;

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
  if (cfg_.ppo.kl_coef > 0) s_ref_logp_.assign(n * N * kActions, 0.0f);
  kl_coef_ = cfg_.ppo.kl_coef;
  s_actions_.resize(n * N);
  s_edge_.assign(n * N, -1);
  s_prev_.assign(n * N, -1);
  prev_action_.assign(static_cast<size_t>(cfg_.envs) * N, -1);
  prev_trip_.assign(static_cast<size_t>(cfg_.envs) * N, -1);
  replay_.assign(cfg_.envs, EpisodeReplay(static_cast<int>(N)));
  s_rule_stop_.assign(n * N, -1);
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
    run["resume_rule"] = cfg_.stagger_starts
                             ? "checkpoints keep the running episodes' actions; --resume replays them and continues exactly"
                             : "checkpoints are taken where every episode has just ended; --resume continues exactly";
    f.stream() << run.dump(2) << "\n";
    f.commit();
    if (cfg_.stagger_starts) stagger_starts();
  }
  venv_.observe(obs_.view());
}

void Trainer::stagger_starts() {
  const int episode_steps = static_cast<int>(std::lround(cfg_.env.episodes.duration_s / cfg_.env.decision_interval_s));
  const std::vector<int32_t> none(venv_.N(), -1);  // the activated AVs are not commanded before the offset
  for_each_env([&](int b) {
    const int offset = static_cast<int>(static_cast<long long>(b) * episode_steps / cfg_.envs);
    for (int t = 0; t < offset; ++t) replay_step(b, none.data());
  });
}

void Trainer::for_each_env(const std::function<void(int)>& f) {
  // Exceptions must not leave an OpenMP region: the first error (in env order) is rethrown after it.
  int failed = cfg_.envs;
  std::string error;
#pragma omp parallel for schedule(dynamic, 1)
  for (int b = 0; b < cfg_.envs; ++b) {
    try {
      f(b);
    } catch (const std::exception& e) {
#pragma omp critical(trainer_env_error)
      if (b < failed) {
        failed = b;
        error = e.what();
      }
    }
  }
  if (failed < cfg_.envs) throw InvariantError("environment " + std::to_string(failed) + ": " + error);
}

// The rollout's order: the env's rule (a teacher, or the labelling rule) sees the state, then it is stepped.
void Trainer::replay_step(int b, const int32_t* actions) {
  std::vector<int32_t> scratch(venv_.N(), -1);
  if (!teachers_.empty()) teachers_[b]->act(venv_.env(b), scratch.data());
  if (venv_.env(b).step(actions).truncated)
    throw InvariantError("an episode's action log reaches its end (--stagger-starts offset or checkpoint)");
  replay_[b].append(actions);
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
  double policy = log.episode_throughput_pct, nc = log.nc_throughput_pct;
  if (cfg_.stagger_starts) {
    // Staggered episodes end a few per iteration: a round is `envs` of them, as with aligned starts.
    const double n = log.episodes_finished;
    guard_pool_.policy_sum += policy * n;
    guard_pool_.nc_sum += nc * n;
    guard_pool_.episodes += log.episodes_finished;
    if (guard_pool_.episodes < cfg_.envs) return;
    policy = guard_pool_.policy_sum / guard_pool_.episodes;
    nc = guard_pool_.nc_sum / guard_pool_.episodes;
    guard_pool_ = {};
  }
  const double gap = nc - policy;
  bad_rounds_ = gap > cfg_.collapse.margin_pct ? bad_rounds_ + 1 : 0;
  if (bad_rounds_ < cfg_.collapse.patience) return;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "stopped at iteration %d by the collapse guard: for %d rounds of training episodes the policy's "
                "throughput stayed more than %.1f points below no control on the same episodes (last round: "
                "policy %.1f %%, NC %.1f %%)",
                iteration_, bad_rounds_, cfg_.collapse.margin_pct, policy, nc);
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
  // The KL coefficient's schedule runs over PPO's iterations (after any imitation).
  const int imitation = cfg_.teacher.total();
  ppo.kl_coef = !kl_penalised()           ? 0.0
                : cfg_.kl_adapt_target > 0 ? kl_coef_
                                           : linear_schedule(cfg_.ppo.kl_coef, cfg_.kl_coef_final, iteration_ - imitation,
                                                             cfg_.iterations - imitation);
  log.lr = adam.lr;
  log.entropy_coef = ppo.entropy_coef;
  log.kl_coef = ppo.kl_coef;
  double kl_ref_last_epoch = 0.0;
  for (int epoch = 0; epoch < cfg_.epochs && !stop; ++epoch) {
    kl_last_epoch = 0.0;
    kl_ref_last_epoch = 0.0;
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
                                    (s_ret_[i] - v_shift) / v_scale, &s_logp_av_[static_cast<size_t>(i) * N],
                                    &s_prev_[static_cast<size_t>(i) * N],
                                    kl_penalised() ? &s_ref_logp_[static_cast<size_t>(i) * N * kActions] : nullptr};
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
        kl_ref_last_epoch += t.kl_ref;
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
  log.kl_ref_per_av = av_last_epoch ? kl_ref_last_epoch / av_last_epoch : 0.0;
  if (ppo.kl_coef > 0 && cfg_.kl_adapt_target > 0) adapt_kl_coef(log.kl_ref_per_av);
  log.grad_norm = updates ? gnorm / updates : 0.0;
  log.updates = updates;
  log.timing.update_s = seconds_since(update_t0);
  log.timing.update_forward_thread_s = grad_timing.forward_s;
  log.timing.update_backward_thread_s = grad_timing.backward_s;
}

void Trainer::adapt_kl_coef(double kl_per_av) {
  // RLlib's rule (PPO's KLCoeffMixin.update_kl): after the iteration, from its measured KL.
  if (kl_per_av > 2.0 * cfg_.kl_adapt_target)
    kl_coef_ *= 1.5;
  else if (kl_per_av < 0.5 * cfg_.kl_adapt_target)
    kl_coef_ *= 0.5;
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
      save_final_policy();
      return RunOutcome::Stopped;
    }
  }
  save_final_policy();
  return RunOutcome::Done;
}

}  // namespace fastsim::rl
