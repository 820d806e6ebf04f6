// Every option of a training run, with the defaults of SPEC §7; written out as run.json.
#pragma once
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rl/av_rules.hpp"
#include "rl/env_config.hpp"
#include "rl/nn/actor_critic.hpp"
#include "rl/nn/adam.hpp"
#include "rl/nn/ppo_loss.hpp"
#include "sim/common/error.hpp"

namespace fastsim::rl {

// Stops a run whose policy makes the training episodes' traffic much worse than no control on the
// same episodes (issue 15): margin in throughput points, patience in rounds of finished episodes.
struct CollapseGuard {
  bool on = true;
  double margin_pct = 5.0;
  int patience = 3;
};

// Version of run.json / the trainer state; a run of another version is not resumed.
constexpr int kRunFormat = 2;

// The trainer's network: the paper's actor, and the critic at half its width with one head (--critic-d
// 32 --critic-ff 64 --critic-heads 1). Measured (issue 18, docs/tuning.md): half width was 1.35x the
// training rate with 2 threads; one head instead of the actor's 4 (8 wide each at this width) another
// 1.46x (fastsim-bench --only train: 735 vs 504 env-steps/s); the same learning as the actor-sized critic over the main job's 40
// iterations (explained variance 0.86-0.87 for all three; a 16 / 32 critic reached only 0.70).
inline nn::ModelConfig trainer_model_defaults() {
  nn::ModelConfig m;
  m.features = kFeatures;  // the network reads the env's tensors (rl/env_config.hpp)
  m.actions = kActions;
  m.critic_d = 32;
  m.critic_ff = 64;
  m.critic_heads = 1;
  return m;
}

// Imitation before PPO (issue 19): for the first `iterations` the activated AVs drive by a hand-written
// rule, the actor learns to imitate it (cross-entropy on the rule's actions) and the critic learns the
// rule's returns; PPO then starts from the imitated policy instead of the full-speed prior. The rule
// finds what PPO's exploration around full speed does not (a hold is worth points only when many AVs
// keep it for minutes, docs/tuning.md).
// With relabel_iterations the imitation goes on with the student driving (its sampled actions) and
// the teacher only labelling the states the student reaches (DAgger, Ross et al. 2011): a student that
// only saw the teacher's states does not know how to leave the ones its own mistakes lead to.
struct TeacherConfig {
  AvRuleSpec rule;              // name "" (none), "av-hold" or "av-yield"
  int iterations = 0;           // the teacher drives
  int relabel_iterations = 0;   // then the student drives, the teacher labels
  // > 0: at every checkpoint of the relabelling and at its end the student is evaluated greedily on
  // this many training episodes per input rate, next to no control on them, and the imitation ends
  // with the best student so far (DAgger's iterates oscillate: the last one is not the best).
  int select_episodes = 0;
  // What "best" means: "throughput" (mean gain over the rates in points) or "t_wait" (mean cut of
  // T_wait, SPEC 8's on-ramp metric, in % of no control's).
  std::string select_by = "throughput";
  int total() const { return iterations + relabel_iterations; }
};

struct TrainConfig {
  std::string map = "lane_drop";
  uint64_t seed = 8715736;  // the first of the paper's seeds
  int iterations = 40;
  int envs = 8;     // B environments stepped in parallel
  int steps = 300;  // env-steps per environment and iteration (1 s each)
  int epochs = 3;
  int minibatches = 4;
  double gamma = 0.98;
  double lambda = 0.95;
  int checkpoint_every = 4;  // iterations; checkpoints are taken where every episode just ended (unless staggered)
  // Environment b starts its first episode b / envs of the way in (its activated AVs uncommanded until
  // there), so that episodes end at different iterations and every batch holds every phase of an
  // episode; a checkpoint then falls inside episodes, which a resumed run replays
  // (rl/ppo/episode_replay.hpp), and the collapse guard pools finished episodes into rounds of `envs`.
  bool stagger_starts = false;
  bool value_norm = true;    // the critic predicts returns normalised by their running mean and std
  double target_kl = 0.02;   // per-AV approx. KL at which an iteration's updates stop (1.5x); <= 0: never
  // Initial probability of the full-speed action (the default driver's speed) for an AV with all six
  // actions allowed: the first policy drives like no control and explores around it. The head starts
  // at 1 % of its Xavier scale so that this prior, not random weights, sets the first policy.
  double init_full_speed_prob = 0.95;
  // Linear schedules (rl/ppo/schedule.hpp): the value at the run's last iteration; none = constant.
  std::optional<double> lr_final, entropy_coef_final, kl_coef_final;
  // The KL penalty (nn::PpoCoefficients::kl_coef, its first coefficient; 0: none) measures the policy
  // against "rollout" (the policy that sampled the batch, as RLlib's PPO does) or "student" (the policy
  // the imitation ended with, kept fixed: fine-tuning that stays near what imitation found).
  std::string kl_reference = "rollout";
  // > 0: the coefficient adapts as RLlib's does after every PPO iteration: x1.5 when the iteration's
  // mean KL per AV exceeded twice this target, x0.5 when it stayed below half of it.
  double kl_adapt_target = 0.0;
  CollapseGuard collapse;
  TeacherConfig teacher;
  EnvConfig env;             // AV share, observation range, reward, episodes
  nn::ModelConfig model = trainer_model_defaults();
  nn::AdamConfig adam;
  nn::PpoCoefficients ppo;
};

// An integer field read from JSON with its range checked: nlohmann's get<int>() of 1e300 or of -1 into
// an unsigned type is undefined behaviour (found by fuzz/run_json). Throws InputError naming `what`.
template <class I>
I json_integer(const nlohmann::json& v, const std::string& what) {
  const auto lo = std::numeric_limits<I>::min();
  const auto hi = std::numeric_limits<I>::max();
  bool ok = v.is_number_integer();
  if (ok && v.is_number_unsigned()) {
    ok = v.get<uint64_t>() <= static_cast<uint64_t>(hi);
  } else if (ok) {
    const int64_t x = v.get<int64_t>();
    ok = x >= static_cast<int64_t>(lo) && (x < 0 || static_cast<uint64_t>(x) <= static_cast<uint64_t>(hi));
  }
  if (!ok)
    throw InputError(what + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     v.dump());
  return v.is_number_unsigned() ? static_cast<I>(v.get<uint64_t>()) : static_cast<I>(v.get<int64_t>());
}

nlohmann::json to_json(const TrainConfig& c);
TrainConfig train_config_from_json(const nlohmann::json& j, const std::string& source);  // throws InputError

// The configuration as the trainer will run it, or InputError naming the option that is out of range
// (every number, the model's sizes); the Trainer checks it before it builds or writes anything.
TrainConfig validated(TrainConfig c);

// The first setting (other than the iteration budget) in which two runs differ, as "key a vs b";
// "" if they are the same run.
std::string run_difference(const TrainConfig& a, const TrainConfig& b);

}  // namespace fastsim::rl
