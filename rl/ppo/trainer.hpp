// Clipped PPO with GAE (SPEC §7) over the vectorised environments and the actor-critic. Rollouts and
// gradients are OpenMP-parallel with fixed reduction orders: the same seed gives the same run at any
// thread count. Outputs in the run directory: run.json, train.csv, checkpoint.bin (taken where every
// episode has just ended, or with staggered starts holding the running episodes' actions, so that a
// resumed run continues exactly), policy.bin.
#pragma once
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "rl/av_rules.hpp"
#include "rl/nn/actor_critic.hpp"
#include "rl/nn/adam.hpp"
#include "rl/ppo/episode_replay.hpp"
#include "rl/ppo/train_config.hpp"
#include "rl/ppo/train_log.hpp"
#include "rl/vec_env.hpp"
#include "sim/common/rng.hpp"
#include "sim/metrics/metrics.hpp"

namespace fastsim::rl {

// Running mean and variance of the returns (all samples so far): the critic predicts
// (return - mean) / std, so the value loss stays O(1) whatever the scale of the reward (returns of
// 50-80 gave value losses of 10^3 and gradient norms of 10^5 against a clip of 0.5).
struct ReturnStats {
  double mean = 0.0, var = 1.0, count = 0.0;
  double std() const { return std::sqrt(var) + 1e-8; }
  void add(const std::vector<double>& x);
};

enum class RunOutcome { Done, Stopped, Collapsed };

class Trainer {
 public:
  // A new run in out_dir (created), or with resume = true the run found there (run.json, checkpoint.bin).
  Trainer(const RlMap& map, const RouteTable& routes, TrainConfig cfg, std::string out_dir, bool resume);

  // Trains up to cfg.iterations; progress is called after every iteration. A set stop flag ends the
  // run after the current iteration (Stopped). Collapsed: the collapse guard stopped the run;
  // collapse_message() says why and where the last good checkpoint is (policy.bin then holds its policy).
  RunOutcome run(const std::function<void(const IterationLog&)>& progress, const std::atomic<bool>* stop = nullptr);
  const std::string& collapse_message() const { return collapse_message_; }

  const TrainConfig& config() const { return cfg_; }
  const nn::ParamVector<float>& params() const { return params_; }
  const nn::ActorCritic<float>& model() const { return model_; }
  int iteration() const { return iteration_; }
  std::string checkpoint_path() const { return out_dir_ + "/checkpoint.bin"; }
  std::string policy_path() const { return out_dir_ + "/policy.bin"; }
  // The newest checkpoint taken while the training episodes were within the guard's margin of NC.
  std::string good_checkpoint_path() const { return out_dir_ + "/checkpoint-good.bin"; }
  // Student selection (TeacherConfig::select_episodes): the best relabelled student so far, and the
  // evaluation of each one (student_selection.csv).
  std::string best_student_path() const { return out_dir_ + "/student-best.bin"; }
  // --kl-reference student: the student the KL penalty measures PPO's policy against, fixed when PPO starts.
  std::string kl_reference_path() const { return out_dir_ + "/kl-reference.bin"; }
  double kl_coef() const { return kl_coef_; }  // the KL penalty's coefficient for the next iteration
  int best_student_iteration() const { return best_student_iteration_; }  // -1: none evaluated
  double best_student_gain_pts() const { return best_student_gain_pts_; }
  const ReturnStats& return_stats() const { return returns_; }

 private:
  // This iteration imitates the teacher rule (TrainConfig::teacher) instead of running PPO.
  bool teaching() const { return !teachers_.empty() && iteration_ < cfg_.teacher.total(); }
  bool teacher_drives() const { return !teachers_.empty() && iteration_ < cfg_.teacher.iterations; }
  IterationLog iterate();
  // One rollout's buffers and counts (trainer_rollout.cpp).
  struct RolloutState {
    RolloutState(int B, int N, double v_shift, double v_scale, bool teaching, bool teacher_drives);
    std::vector<float> rewards;
    std::vector<uint8_t> trunc;
    std::vector<int32_t> actions;  // [B x N] the actions that drive this step
    std::vector<int32_t> rule_labels;  // [B x N] the reference rule's actions (diagnostics), when it only labels
    std::vector<nn::SampleCache<float>> caches;
    std::vector<nn::SampleCache<float>> ref_caches;  // the student's forward passes (--kl-reference student)
    std::vector<double> step_flops;
    std::vector<EpisodeId> running, finished;
    double v_shift, v_scale;  // the critic's normalised values to returns' units
    bool teaching, teacher_drives;
    double reward_sum = 0.0, throughput_sum = 0.0;
    int with_avs = 0;
    long long av_decisions = 0, tokens = 0;
    std::array<long long, kActions> counts{};
  };
  void rollout(IterationLog& log);
  void act_step(int t, RolloutState& r, IterationLog& log);
  void previous_actions(int b, const float* action_mask, bool teaching, int32_t* prev);
  void record_decisions(int i, int b, const int32_t* teacher_labels, RolloutState& r);
  void simulate_step(int t, RolloutState& r, IterationLog& log);
  void tally_step(int t, RolloutState& r, IterationLog& log);
  void finish_rollout(RolloutState& r, IterationLog& log);
  void update(IterationLog& log);
  bool kl_penalised() const { return cfg_.ppo.kl_coef > 0 && !teaching(); }
  void fix_kl_reference();  // --kl-reference student: the student, from params_ or kl-reference.bin
  void reference_log_probs(int i, int b, RolloutState& r);  // sample i's reference distributions
  void adapt_kl_coef(double kl_per_av);
  void init_policy_prior();
  void stagger_starts();                 // a new run with --stagger-starts: each env's first episode advanced
  void replay_step(int b, const int32_t* actions);  // one logged step of env b, as the rollout took it
  void for_each_env(const std::function<void(int)>& f);  // f(b) for every env in parallel; rethrows the first error
  void uncontrolled_reference(const std::vector<EpisodeId>& finished, IterationLog& log) const;
  void check_collapse(const IterationLog& log);
  void save_checkpoint(const std::string& path) const;
  void load_checkpoint();
  void write_csv() const;
  void diagnose();  // diagnostics.csv's rows of this iteration (rl/ppo/decision_diagnostics.hpp)
  void save_policy(const float* params, size_t n, int iteration) const { save_params(policy_path(), params, n, iteration); }
  void save_params(const std::string& path, const float* params, size_t n, int iteration) const;
  bool selecting_student() const;
  void save_final_policy();
  void select_student();
  void write_selection_csv() const;
  // Greedy on the selection episodes: each rate's gain over no control by select_by's measure
  // (TeacherConfig::select_by: "throughput" points or "t_wait" cut in %), appended to `row` when given,
  // and their mean.
  double greedy_gain_pts(const float* params, std::ostringstream* row, const std::string& select_by);
  // After the collapse guard fired: which policy (if any) policy.bin gets, said in collapse_message_.
  void finish_collapsed();

  const RlMap& map_;
  const RouteTable& routes_;
  TrainConfig cfg_;
  std::string out_dir_;
  nn::ActorCritic<float> model_;
  nn::ParamVector<float> params_, grads_;
  nn::ParamVector<float> kl_ref_params_;  // --kl-reference student (empty until PPO starts)
  double kl_coef_ = 0.0;                  // the KL penalty's coefficient (adapted with --kl-adapt-target)
  nn::AdamState<float> adam_;
  VecEnv venv_;
  std::vector<Rng> policy_rngs_;  // one per environment
  std::vector<std::unique_ptr<AvRule>> teachers_;  // one per environment, when the run has a teacher
  Rng shuffle_rng_;
  int iteration_ = 0;
  long long env_steps_ = 0;
  double wall_before_s_ = 0.0;  // wall time of this run before its last --resume
  std::vector<std::string> csv_rows_;
  std::vector<std::string> diag_rows_;  // diagnostics.csv
  ReturnStats returns_;
  long long episodes_total_ = 0;
  int bad_rounds_ = 0;        // consecutive rounds of episodes below NC by more than the margin
  struct GuardPool {          // staggered starts: the round of episodes being gathered
    double policy_sum = 0.0, nc_sum = 0.0;
    int episodes = 0;
  } guard_pool_;
  int good_iteration_ = -1;   // iteration of checkpoint-good.bin (-1: none yet)
  std::string collapse_message_;
  std::vector<Metrics> select_nc_;             // per input rate: NC on the selection episodes
  int best_student_iteration_ = -1;
  // Mean over the rates of the student's gain over NC: throughput points, or % of NC's T_wait cut
  // (TeacherConfig::select_by).
  double best_student_gain_pts_ = 0.0;
  std::vector<std::string> selection_rows_;

  // rollout storage, [T x B] samples
  BatchBuffers obs_, final_obs_;
  std::vector<float> s_state_mask_, s_features_, s_av_mask_, s_obs_mask_, s_action_mask_;
  std::vector<int32_t> s_av_row_, s_actions_;
  std::vector<int32_t> s_prev_;     // [T x B x N] each AV's action of the previous step (-1: none); persist
  std::vector<int32_t> prev_action_, prev_trip_;  // [B x N] the last step's action per slot, and whose it was
  std::vector<EpisodeReplay> replay_;  // [B] the actions applied since each env's episode began
  std::vector<int32_t> s_edge_;     // [T x B x N] each activated AV's edge (-1: empty slot)
  std::vector<int8_t> s_rule_stop_;  // [T x B x N] 1 where the teacher rule would stop the AV (-1: no rule)
  std::vector<double> s_logp_av_;  // [T x B x N] each slot's log-probability when sampled
  std::vector<float> s_ref_logp_;  // [T x B x N x actions] the KL penalty's reference distributions
  std::vector<double> s_logp_, s_value_, s_reward_, s_final_value_, s_adv_, s_ret_;
  std::vector<uint8_t> s_trunc_;
  std::vector<int> s_num_avs_, s_num_tokens_;  // activated AVs and existing vehicles per sample
  nn::SampleView stored(int i) const;
};

}  // namespace fastsim::rl
