// What one PPO iteration did, as a row of train.csv (SPEC §7): progress, the episodes' throughput next
// to no control on the same episodes, the losses in the units they are optimised in, per-AV entropy
// and KL (the joint figures grow with the number of activated AVs), and the AVs' action shares.
#pragma once
#include <array>
#include <string>

#include "rl/env_config.hpp"

namespace fastsim::rl {

// Where an iteration's wall time went. The rollout's parts are sequential phases (wall seconds); the
// update's forward and backward are thread-seconds, so their shares of the update split its wall time.
struct IterationTiming {
  double rollout_s = 0.0, sim_s = 0.0, act_s = 0.0;  // act: the network's forward passes in the rollout
  double nc_reference_s = 0.0;                       // the collapse guard's uncontrolled episodes
  double update_s = 0.0, optimiser_s = 0.0;          // optimiser: gradient clip + Adam
  double update_forward_thread_s = 0.0, update_backward_thread_s = 0.0;
  double forward_flops = 0.0;  // of one forward pass per rollout sample, summed (ActorCritic::forward_flops)
};

struct IterationLog {
  int iteration = 0;
  long long env_steps = 0;
  double wall_s = 0.0, env_steps_per_s = 0.0;
  double mean_reward = 0.0;  // per env-step
  int episodes_finished = 0;
  long long episodes_total = 0;         // training episodes finished so far in the run
  double episode_throughput_pct = -1;   // mean over episodes finished in this iteration (-1: none)
  double nc_throughput_pct = -1;        // no control on the same episodes (-1: none or guard off)
  double policy_loss = 0.0;             // clipped surrogate per AV decision
  double value_loss = 0.0;              // squared error in the critic's normalised units
  double explained_variance = 0.0;      // of the returns by the rollout's values
  double entropy_per_av = 0.0, kl_per_av = 0.0, clip_fraction = 0.0, grad_norm = 0.0;
  int updates = 0;                      // minibatch steps taken (fewer than epochs x minibatches: KL stop)
  double decisions_with_avs = 0.0;      // fraction of samples with at least one activated AV
  double avs_per_decision = 0.0;        // activated AVs per sample
  double vehicles_per_decision = 0.0;   // existing vehicles (tokens) per sample
  std::array<double, kActions> action_share{};  // among activated AVs' decisions in the rollout
  double lr = 0.0, entropy_coef = 0.0;          // this iteration's, after the schedules
  double kl_coef = 0.0;                         // the KL penalty's coefficient this iteration (0: none)
  double kl_ref_per_av = 0.0;                   // its exact KL to the reference per AV decision, last epoch
  bool teacher = false;                         // the teacher rule drove and the actor imitated it
  IterationTiming timing;                       // not in train.csv (machine-dependent)
};

extern const char* const kTrainCsvHeader;
std::string csv_row(const IterationLog& log);

}  // namespace fastsim::rl
