// Clipped PPO with GAE (SPEC §7) over the vectorised environments and the actor-critic. Rollouts and
// gradients are OpenMP-parallel with fixed reduction orders: the same seed gives the same run at any
// thread count. Outputs in the run directory: run.json, train.csv, checkpoint.bin (taken where every
// episode has just ended, so that a resumed run continues exactly), policy.bin.
#pragma once
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "rl/nn/actor_critic.hpp"
#include "rl/nn/adam.hpp"
#include "rl/ppo/train_config.hpp"
#include "rl/vec_env.hpp"
#include "sim/rng.hpp"

namespace fastsim::rl {

struct IterationLog {
  int iteration = 0;
  long long env_steps = 0;
  double wall_s = 0.0, env_steps_per_s = 0.0;
  double mean_reward = 0.0;  // per env-step
  int episodes_finished = 0;
  double episode_throughput_pct = -1;  // mean over episodes finished in this iteration (-1: none)
  double policy_loss = 0.0, value_loss = 0.0, entropy = 0.0, approx_kl = 0.0, clip_fraction = 0.0, grad_norm = 0.0;
  double decisions_with_avs = 0.0;  // fraction of samples with at least one activated AV
};

class Trainer {
 public:
  // A new run in out_dir (created), or with resume = true the run found there (run.json, checkpoint.bin).
  Trainer(const Map& map, const RouteTable& routes, TrainConfig cfg, std::string out_dir, bool resume);

  // Trains up to cfg.iterations; progress is called after every iteration. A set stop flag ends the
  // run after the current iteration.
  void run(const std::function<void(const IterationLog&)>& progress, const std::atomic<bool>* stop = nullptr);

  const TrainConfig& config() const { return cfg_; }
  const std::vector<float>& params() const { return params_; }
  const nn::ActorCritic<float>& model() const { return model_; }
  int iteration() const { return iteration_; }
  std::string checkpoint_path() const { return out_dir_ + "/checkpoint.bin"; }
  std::string policy_path() const { return out_dir_ + "/policy.bin"; }

 private:
  IterationLog iterate();
  void rollout(IterationLog& log);
  void update(IterationLog& log);
  void save_checkpoint() const;
  void load_checkpoint();
  void write_csv() const;
  void save_policy() const;

  const Map& map_;
  TrainConfig cfg_;
  std::string out_dir_;
  nn::ActorCritic<float> model_;
  std::vector<float> params_, grads_;
  nn::AdamState<float> adam_;
  VecEnv venv_;
  std::vector<Rng> policy_rngs_;  // one per environment
  Rng shuffle_rng_;
  int iteration_ = 0;
  long long env_steps_ = 0;
  double wall_before_s_ = 0.0;  // wall time of earlier sessions of this run
  std::vector<std::string> csv_rows_;

  // rollout storage, [T x B] samples
  BatchBuffers obs_, next_obs_, final_obs_;
  std::vector<float> s_state_mask_, s_features_, s_av_mask_, s_obs_mask_, s_action_mask_;
  std::vector<int32_t> s_av_row_, s_actions_;
  std::vector<double> s_logp_, s_value_, s_reward_, s_final_value_, s_adv_, s_ret_;
  std::vector<uint8_t> s_trunc_;
  std::vector<int> s_num_avs_;
  nn::SampleView stored(int i) const;
};

}  // namespace fastsim::rl
