# The RL side: environment adapter (tensors, masks, actions, reward). Depends on sim, never the reverse.
add_library(fastsim_rl
  activation.cpp
  activation_slots.cpp
  av_hold_rule.cpp
  av_yield_rule.cpp
  av_merge_rule.cpp
  av_stagger_rule.cpp
  av_rules.cpp
  env.cpp
  movements.cpp
  replay_tags.cpp
  observation.cpp
  signal_yield_rule.cpp
  rl_scenario.cpp
  vec_env.cpp
)
target_link_libraries(fastsim_rl PUBLIC fastsim_sim fastsim_control)

add_subdirectory(nn)

# PPO trainer and evaluator.
add_library(fastsim_ppo
  ppo/train_config.cpp
  ppo/train_log.cpp
  ppo/advantages.cpp
  ppo/decision_diagnostics.cpp
  ppo/trainer.cpp
  ppo/trainer_files.cpp
  ppo/trainer_rollout.cpp
  ppo/trainer_selection.cpp
  ppo/ppo_alone_defaults.cpp
  ppo/episode_replay.cpp
  ppo/evaluate.cpp
  ppo/loaded_policy.cpp
)
target_link_libraries(fastsim_ppo PUBLIC fastsim_rl fastsim_nn fastsim_control)
