// The rollout of a PPO iteration: B environments x T decisions, each sample's observation, actions,
// log-probabilities and value stored; then GAE and the advantages' normalisation.
#include <algorithm>

#include "rl/nn/checkpoint.hpp"
#include "rl/ppo/advantages.hpp"
#include "rl/ppo/decision_diagnostics.hpp"
#include "rl/ppo/policy.hpp"
#include "rl/ppo/trainer.hpp"
#include "sim/common/wall_clock.hpp"

namespace fastsim::rl {
namespace {

// The identity previous_actions() gives a virtual signal's slot (any value no trip index takes).
constexpr int kMovementSlot = -2;

template <class V>
void copy_into(V& dst, size_t at, const typename V::value_type* src, size_t n) {
  std::copy(src, src + n, dst.begin() + static_cast<long>(at * n));
}

}  // namespace

Trainer::RolloutState::RolloutState(int B, int N, double shift, double scale, bool teach, bool teacher_drive)
    : rewards(B),
      trunc(B),
      actions(static_cast<size_t>(B) * N),
      rule_labels(static_cast<size_t>(B) * N, -1),
      caches(B),
      ref_caches(B),
      step_flops(B, 0.0),
      running(B),
      v_shift(shift),
      v_scale(scale),
      teaching(teach),
      teacher_drives(teacher_drive) {}

void Trainer::rollout(IterationLog& log) {
  // The critic predicts normalised returns; GAE works in the returns' own units.
  RolloutState r(cfg_.envs, venv_.N(), cfg_.value_norm ? returns_.mean : 0.0, cfg_.value_norm ? returns_.std() : 1.0,
                 teaching(), teacher_drives());
  log.teacher = r.teaching;
  if (kl_penalised() && cfg_.kl_reference == "student") fix_kl_reference();
  const auto rollout_t0 = WallClock::now();
  for (int t = 0; t < cfg_.steps; ++t) {
    act_step(t, r, log);
    simulate_step(t, r, log);
    tally_step(t, r, log);
  }
  finish_rollout(r, log);
  log.timing.rollout_s = seconds_since(rollout_t0);
  const auto nc_t0 = WallClock::now();
  if (cfg_.collapse.on) uncontrolled_reference(r.finished, log);
  log.timing.nc_reference_s = seconds_since(nc_t0);
}

// Stores every environment's observation as sample t * B + b and acts on it (the policy samples; while
// imitating, the teacher labels and maybe drives).
void Trainer::act_step(int t, RolloutState& r, IterationLog& log) {
  const int B = cfg_.envs, C = venv_.C(), N = venv_.N();
  const auto t0 = WallClock::now();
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
    int32_t* actions = &r.actions[static_cast<size_t>(b) * N];
    int32_t* prev = &s_prev_[static_cast<size_t>(i) * N];
    previous_actions(b, o.action_mask, r.teaching, prev);
    Decision d = act(model_, params_.data(), stored(i), r.caches[b], &policy_rngs_[b], actions,
                     &s_logp_av_[static_cast<size_t>(i) * N], prev, r.teaching ? 0.0 : cfg_.ppo.persist);
    int32_t* label = &s_actions_[static_cast<size_t>(i) * N];
    std::copy(actions, actions + N, label);
    if (r.teaching) {  // the rule labels (and drives, or the student does); the policy's probabilities of the labels
      teachers_[b]->act(venv_.env(b), label);
      if (r.teacher_drives) std::copy(label, label + N, actions);
      d.logp = log_prob(r.caches[b], stored(i), label, &s_logp_av_[static_cast<size_t>(i) * N]);
    }
    record_decisions(i, b, r.teaching ? label : nullptr, r);
    if (kl_penalised()) reference_log_probs(i, b, r);
    std::copy(actions, actions + N, &prev_action_[static_cast<size_t>(b) * N]);
    s_logp_[i] = d.logp;
    s_value_[i] = r.v_shift + r.v_scale * d.value;
    s_num_avs_[i] = d.num_avs;
    s_num_tokens_[i] = static_cast<int>(r.caches[b].token_row.size());
    r.step_flops[b] = model_.forward_flops(r.caches[b]);
  }
  log.timing.act_s += seconds_since(t0);
}

// --kl-reference student: the policy PPO starts from (the imitation's last, or best, student) is the
// reference; it is written to kl-reference.bin so that a resumed run measures against the same one.
void Trainer::fix_kl_reference() {
  if (!kl_ref_params_.empty()) return;
  if (iteration_ == cfg_.teacher.total()) {
    kl_ref_params_ = params_;
    save_params(kl_reference_path(), params_.data(), params_.size(), iteration_);
    return;
  }
  const nn::Checkpoint c = nn::load_checkpoint(kl_reference_path());
  nn::check_matches(c, kl_reference_path(), cfg_.model, model_.layout());
  kl_ref_params_.assign(c.params.begin(), c.params.end());
}

// The KL penalty's reference distributions of sample i: the rollout policy's own (its forward pass is in
// the env's cache; the persistent mixture is the behaviour, not the policy), or the student's.
void Trainer::reference_log_probs(int i, int b, RolloutState& r) {
  float* out = &s_ref_logp_[static_cast<size_t>(i) * venv_.N() * kActions];
  if (cfg_.kl_reference == "student") {
    model_.forward(kl_ref_params_.data(), stored(i), r.ref_caches[b]);
    slot_log_probs(r.ref_caches[b], stored(i), out);
  } else {
    slot_log_probs(r.caches[b], stored(i), out);
  }
}

// Each slot's action of the previous step where the same AV decided then and may repeat it (persistent
// exploration), -1 elsewhere; remembers whose slot it is for the next step.
void Trainer::previous_actions(int b, const float* action_mask, bool teaching, int32_t* prev) {
  const int N = venv_.N();
  const Env& env = venv_.env(b);
  for (int k = 0; k < N; ++k) {
    const size_t j = static_cast<size_t>(b) * N + k;
    const int v = env.slot_vehicle(k);
    // A virtual signal's slot is its movement for the whole episode; an AV's is its trip while activated.
    const int trip = v >= 0 ? env.world().trip[v] : cfg_.env.virtual_signals ? kMovementSlot : -1;
    const int a = prev_action_[j];
    prev[k] = !teaching && cfg_.ppo.persist > 0 && trip != -1 && trip == prev_trip_[j] && a >= 0 &&
                      action_mask[k * kActions + a] > 0
                  ? a
                  : -1;
    prev_trip_[j] = trip;
  }
}

// Sample i's AVs' edges and, with a teacher rule, whether it would stop each of them (its labels, or,
// after the imitation, what it would do: it keeps labelling for the diagnostics only).
void Trainer::record_decisions(int i, int b, const int32_t* teacher_labels, RolloutState& r) {
  const int N = venv_.N();
  const Env& env = venv_.env(b);
  int32_t* edges = &s_edge_[static_cast<size_t>(i) * N];
  int8_t* rule_stop = &s_rule_stop_[static_cast<size_t>(i) * N];
  const int32_t* labels = teacher_labels;
  if (!labels && !teachers_.empty()) {
    int32_t* scratch = &r.rule_labels[static_cast<size_t>(b) * N];
    teachers_[b]->act(env, scratch);
    labels = scratch;
  }
  for (int k = 0; k < N; ++k) {
    const int v = env.slot_vehicle(k);
    const bool active = v >= 0 && s_av_mask_[static_cast<size_t>(i) * N + k] > 0;
    edges[k] = active ? map_.net.lanes[env.world().lane[v]].edge : -1;
    rule_stop[k] = active && labels ? static_cast<int8_t>(labels[k] == kFirstSpeedAction) : -1;
  }
}

// One decision interval of every environment; a truncated episode's final state is valued for GAE.
void Trainer::simulate_step(int t, RolloutState& r, IterationLog& log) {
  const int B = cfg_.envs, C = venv_.C(), N = venv_.N();
  auto t0 = WallClock::now();
  for (int b = 0; b < B; ++b) r.running[b] = venv_.env(b).episode();
  const BatchView fin = final_obs_.view();
  venv_.step(r.actions.data(), r.rewards.data(), r.trunc.data(), obs_.view(), &fin);
  log.timing.sim_s += seconds_since(t0);
  t0 = WallClock::now();
#pragma omp parallel for schedule(static)
  for (int b = 0; b < B; ++b) {
    const int i = t * B + b;
    s_reward_[i] = r.rewards[b];
    s_trunc_[i] = r.trunc[b];
    s_final_value_[i] = 0.0;
    if (r.trunc[b] && !teachers_.empty()) teachers_[b]->reset();
    if (r.trunc[b])  // a new episode's trips reuse the old one's numbers: nobody decided before
      std::fill_n(prev_trip_.begin() + static_cast<long>(b) * N, N, -1);
    if (r.trunc[b])
      replay_[b].clear();
    else
      replay_[b].append(&r.actions[static_cast<size_t>(b) * N]);
    if (r.trunc[b]) {
      model_.forward(params_.data(), sample_view(fin.at(b), C, N), r.caches[b]);
      s_final_value_[i] = r.v_shift + r.v_scale * r.caches[b].value;
    }
  }
  log.timing.act_s += seconds_since(t0);
}

// The step's counts for the log, in environment order (the same sums at any thread count).
void Trainer::tally_step(int t, RolloutState& r, IterationLog& log) {
  const int B = cfg_.envs, N = venv_.N();
  for (int b = 0; b < B; ++b) {
    const int i = t * B + b;
    r.reward_sum += r.rewards[b];
    r.with_avs += s_num_avs_[i] > 0;
    r.av_decisions += s_num_avs_[i];
    r.tokens += s_num_tokens_[i];
    log.timing.forward_flops += r.step_flops[b];
    for (int k = 0; k < N; ++k)  // the actions that drove
      if (r.actions[b * N + k] >= 0) ++r.counts[r.actions[b * N + k]];
    if (r.trunc[b] && venv_.env(b).last_episode().valid) {
      r.throughput_sum += venv_.env(b).last_episode().throughput_pct;
      ++log.episodes_finished;
      r.finished.push_back(r.running[b]);
    }
  }
}

// Bootstraps from the state after the last step; GAE per environment, cut at truncations (which
// bootstrap from the final state of their episode instead); the rollout's figures in the log.
void Trainer::finish_rollout(RolloutState& r, IterationLog& log) {
  const int B = cfg_.envs, T = cfg_.steps, C = venv_.C(), N = venv_.N();
  std::vector<double> boot(B);
  const auto boot_t0 = WallClock::now();
#pragma omp parallel for schedule(static)
  for (int b = 0; b < B; ++b) {
    model_.forward(params_.data(), sample_view(obs_.view().at(b), C, N), r.caches[b]);
    boot[b] = r.v_shift + r.v_scale * r.caches[b].value;
  }
  log.timing.act_s += seconds_since(boot_t0);
  compute_gae({B, T, &s_reward_, &s_value_, &s_trunc_, &s_final_value_, &boot}, cfg_.gamma, cfg_.lambda, s_adv_,
              s_ret_);
  log.explained_variance = explained_variance(s_ret_, s_value_);
  if (cfg_.value_norm) returns_.add(s_ret_);
  normalize_advantages(s_adv_, s_num_avs_);
  diagnose();
  log.mean_reward = r.reward_sum / (B * T);
  log.episode_throughput_pct = log.episodes_finished > 0 ? r.throughput_sum / log.episodes_finished : -1.0;
  log.decisions_with_avs = static_cast<double>(r.with_avs) / (B * T);
  log.avs_per_decision = static_cast<double>(r.av_decisions) / (B * T);
  log.vehicles_per_decision = static_cast<double>(r.tokens) / (B * T);
  for (int a = 0; a < kActions; ++a)
    log.action_share[a] = r.av_decisions > 0 ? static_cast<double>(r.counts[a]) / r.av_decisions : 0.0;
  env_steps_ += static_cast<long long>(B) * T;
  episodes_total_ += log.episodes_finished;
  log.episodes_total = episodes_total_;
}

}  // namespace fastsim::rl

namespace fastsim::rl {

void Trainer::diagnose() {
  const RolloutDecisions d{cfg_.envs * cfg_.steps, venv_.N(), s_actions_.data(), s_edge_.data(),
                           teachers_.empty() ? nullptr : s_rule_stop_.data(), s_adv_.data()};
  // The iteration and env-step count this rollout will be logged under (iterate() counts after the update).
  for (std::string& row : diagnostic_rows(iteration_ + 1, env_steps_ + static_cast<long long>(cfg_.envs) * cfg_.steps, map_.net, d)) diag_rows_.push_back(std::move(row));
}

}  // namespace fastsim::rl
