# Catch2 unit / property / scenario tests (tags: [unit] [property] [scenario] [cli]) and CLI tests on
# the built binaries. Benchmarks are not tests. The folders mirror the source tree (sim/<room>/, rl/nn/,
# rl/ppo/, control/, validation/).
find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(fastsim_tests
  main.cpp
  test_helpers.cpp
  sim/models/test_idm.cpp
  sim/models/test_krauss.cpp
  sim/net/test_net_reader.cpp
  sim/step/test_insertion.cpp
  sim/step/test_world.cpp
  sim/step/test_invariants.cpp
  sim/junctions/test_zipper.cpp
  sim/junctions/test_signals.cpp
  sim/junctions/test_priority.cpp
  sim/junctions/test_priority_scenes.cpp
  sim/junctions/test_junction_cases.cpp
  sim/lane_change/test_lane_change.cpp
  sim/lane_change/test_lane_change_prepass.cpp
  sim/traffic/test_episodes.cpp
  sim/io/test_replay.cpp
  control/test_alinea.cpp
  control/test_stagger.cpp
  sim/metrics/test_breakdown.cpp
  sim/metrics/test_metrics.cpp
  rl/test_activation_slots.cpp
  rl/test_env.cpp
  rl/test_no_alloc.cpp
  rl/test_rl_scenario.cpp
  rl/test_virtual_signals.cpp
  rl/nn/nn_test_helpers.cpp
  rl/nn/test_gemm.cpp
  rl/nn/test_layers.cpp
  rl/nn/test_actor_critic.cpp
  rl/nn/test_actor_critic_masks.cpp
  rl/nn/test_checkpoint.cpp
  rl/nn/test_persistent_policy.cpp
  rl/nn/test_kl_penalty.cpp
  rl/ppo/test_trainer.cpp
  rl/ppo/test_trainer_teacher.cpp
  rl/ppo/test_trainer_kl.cpp
  rl/ppo/test_trainer_stagger.cpp
  rl/ppo/test_advantages.cpp
  rl/ppo/test_decision_diagnostics.cpp
  rl/ppo/test_machine_independence.cpp
  rl/ppo/test_ppo_alone_defaults.cpp
  validation/test_validation.cpp
  validation/test_sampling.cpp
)
target_link_libraries(fastsim_tests PRIVATE fastsim_ppo fastsim_validation Catch2::Catch2)
target_compile_definitions(fastsim_tests PRIVATE FASTSIM_TEST_MAPS_DIR="${FASTSIM_MAPS_DIR}")
if(FASTSIM_SANITIZE)
  target_compile_definitions(fastsim_tests PRIVATE FASTSIM_SANITIZED_BUILD=1)
endif()
catch_discover_tests(fastsim_tests)

# Bad input to the built program: a one-line error and a non-zero exit.
set(EXPECT_ERROR ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.sh)
set(RUN $<TARGET_FILE:fastsim-run>)
add_test(NAME cli.unknown_map COMMAND ${EXPECT_ERROR} "unknown map 'nowhere'" ${RUN} --map nowhere --demand 2000)
add_test(NAME cli.negative_demand COMMAND ${EXPECT_ERROR} "--demand: must be a finite number in [0, 20000], got '-5'" ${RUN} --map lane_drop --demand -5)
add_test(NAME cli.bench_zero_envs COMMAND ${EXPECT_ERROR} "--envs: must be a finite number > 0, got '0'" $<TARGET_FILE:fastsim-bench> --envs 0)
add_test(NAME cli.bench_bad_critic COMMAND ${EXPECT_ERROR} "--critic: expected D/FF/HEADS" $<TARGET_FILE:fastsim-bench> --only nn --critic 32/64)
add_test(NAME cli.bench_impossible_critic COMMAND ${EXPECT_ERROR} "--critic 32/64/3: the critic's heads (3" $<TARGET_FILE:fastsim-bench> --only nn --critic 32/64/3)
add_test(NAME cli.bench_phases COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_phases.sh $<TARGET_FILE:fastsim-bench>)
add_test(NAME cli.bad_step_length COMMAND ${EXPECT_ERROR} "step length" ${RUN} --map lane_drop --demand 100 --step-length 0.3)
add_test(NAME cli.av_share_range COMMAND ${EXPECT_ERROR} "--av-share" ${RUN} --map lane_drop --demand 100 --av-share 1.5)
add_test(NAME cli.malformed_net COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_maps.sh ${RUN} ${FASTSIM_MAPS_DIR} $<TARGET_FILE:fastsim-eval>)
add_test(NAME cli.help COMMAND ${RUN} --help)
add_test(NAME cli.bad_car_follow COMMAND ${EXPECT_ERROR} "--cf" ${RUN} --map lane_drop --demand 100 --cf gipps)
set(TRAIN $<TARGET_FILE:fastsim-train>)
set(EVAL $<TARGET_FILE:fastsim-eval>)
add_test(NAME cli.train_bad_variant COMMAND ${EXPECT_ERROR} "--variant" ${TRAIN} --variant xyz)
add_test(NAME cli.train_heads_zero COMMAND ${EXPECT_ERROR} "--heads must be a positive divisor" ${TRAIN} --heads 0 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_heads_negative COMMAND ${EXPECT_ERROR} "--heads must be a positive divisor" ${TRAIN} --heads -4 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_critic_heads_not_dividing COMMAND ${EXPECT_ERROR} "must divide --critic-d, got 32" ${TRAIN} --critic-heads 3 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_d_zero COMMAND ${EXPECT_ERROR} "--d must be in" ${TRAIN} --d 0 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
# Numbers that used to hang, overflow, allocate without bound or be ignored (issue 22).
add_test(NAME cli.run_demand_inf COMMAND ${EXPECT_ERROR} "--demand: must be a finite number" ${RUN} --map lane_drop --demand inf)
add_test(NAME cli.run_duration_inf COMMAND ${EXPECT_ERROR} "--duration: must be a finite number" ${RUN} --map lane_drop --demand 100 --duration inf)
add_test(NAME cli.run_duration_beyond_int COMMAND ${EXPECT_ERROR} "--duration: must be a finite number in" ${RUN} --map lane_drop --demand 100 --duration 3e9)
add_test(NAME cli.run_episodes_huge COMMAND ${EXPECT_ERROR} "--episodes: must be a finite number in [1, 10000]" ${RUN} --map lane_drop --demand 100 --episodes 1000000000)
add_test(NAME cli.train_episode_duration COMMAND ${EXPECT_ERROR} "--episode-duration must be" ${TRAIN} --episode-duration 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_decision_interval COMMAND ${EXPECT_ERROR} "--decision-interval (7.000000 s) must divide" ${TRAIN} --decision-interval 7 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_teacher_iterations_alone COMMAND ${EXPECT_ERROR} "need --teacher av-hold, av-yield, av-merge, av-stagger or signal-yield" ${TRAIN} --teacher-iterations 3 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_teacher_bad_edge COMMAND ${EXPECT_ERROR} "--hold-edge: map lane_drop has no edge 'nowhere'" ${TRAIN} --teacher av-hold --teacher-iterations 2 --hold-edge nowhere --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_clip_nan COMMAND ${EXPECT_ERROR} "--clip must be in (0, 1)" ${TRAIN} --clip nan --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_grad_norm_negative COMMAND ${EXPECT_ERROR} "--max-grad-norm must be" ${TRAIN} --max-grad-norm -1 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_seed_negative COMMAND ${EXPECT_ERROR} "--seed: must be an integer in [0, 18446744073709551615], got '-1'" ${TRAIN} --seed -1)
add_test(NAME cli.eval_av_share_negative COMMAND ${EXPECT_ERROR} "--av-share must be within" ${EVAL} --map lane_drop --av-share -0.5)
add_test(NAME cli.eval_obs_range_negative COMMAND ${EXPECT_ERROR} "--obs-range must be" ${EVAL} --map lane_drop --obs-range -1)
add_test(NAME cli.eval_json_out_unwritable COMMAND ${EXPECT_ERROR} "/nonexistent/x.json: cannot create output file" ${EVAL} --map lane_drop --episodes 1 --json-out /nonexistent/x.json)
add_test(NAME cli.eval_conservative_value COMMAND ${EXPECT_ERROR} "--conservative-avs" ${EVAL} --map lane_drop --conservative-avs maybe)
add_test(NAME cli.train_missing_resume COMMAND ${EXPECT_ERROR} "run.json" ${TRAIN} --resume /nonexistent/run)
add_test(NAME cli.eval_missing_checkpoint COMMAND ${EXPECT_ERROR} "cannot open checkpoint" ${EVAL} --checkpoint /nonexistent/p.bin)
add_test(NAME cli.eval_train_split_rate COMMAND ${EXPECT_ERROR} "training episodes have the map's input rates only" ${EVAL} --map lane_drop --controller nc --split train --demand 1750)
add_test(NAME cli.eval_bad_demand COMMAND ${EXPECT_ERROR} "not a positive rate" ${EVAL} --map lane_drop --demand 2000,-5)
add_test(NAME cli.eval_yield_with_checkpoint COMMAND ${EXPECT_ERROR} "--controller av-yield runs without a policy" ${EVAL} --map three_way --controller av-yield --checkpoint /nonexistent/p.bin)
add_test(NAME cli.train_yield_bad_hold COMMAND ${EXPECT_ERROR} "--yield-max-hold" ${TRAIN} --map three_way --teacher av-yield --teacher-iterations 2 --yield-max-hold 0 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
# CVTSC (issue 20): virtual signals need an intersection, a centralised actor and a policy of them.
add_test(NAME cli.train_cvtsc_no_intersection COMMAND ${EXPECT_ERROR} "map lane_drop has no intersection" ${TRAIN} --map lane_drop --controller cvtsc --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
# A refused run leaves no directory behind (not even the one made for its lock).
add_test(NAME cli.refused_run_leaves_nothing COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/refused_run.sh ${TRAIN})
add_test(NAME cli.train_cvtsc_dvc COMMAND ${EXPECT_ERROR} "--controller cvtsc is centralised" ${TRAIN} --map three_way --controller cvtsc --variant dvc --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_cvtsc_teacher COMMAND ${EXPECT_ERROR} "--controller cvtsc learns from signal-yield" ${TRAIN} --map three_way --controller cvtsc --teacher av-yield --teacher-iterations 2 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.eval_cvtsc_no_checkpoint COMMAND ${EXPECT_ERROR} "--controller cvtsc needs --checkpoint" ${EVAL} --map three_way --controller cvtsc)
# ALINEA (issue 17): where it cannot run, and bad parameters.
add_test(NAME cli.alinea_no_meter COMMAND ${EXPECT_ERROR} "has no meter" ${EVAL} --map on_ramp --controller alinea)
add_test(NAME cli.alinea_with_checkpoint COMMAND ${EXPECT_ERROR} "runs without a policy" ${EVAL} --controller alinea --checkpoint /nonexistent/p.bin)
add_test(NAME cli.alinea_bad_target COMMAND ${EXPECT_ERROR} "--alinea-target: must be a finite number in" ${RUN} --map lane_drop --demand 100 --controller alinea --alinea-target 0)
add_test(NAME cli.alinea_bad_cycle COMMAND ${EXPECT_ERROR} "cycle bounds" ${RUN} --map lane_drop --demand 100 --controller alinea --alinea-min-cycle 30)
add_test(NAME cli.alinea_bad_detector COMMAND ${EXPECT_ERROR} "detector edge '9'" ${RUN} --map lane_drop --demand 100 --controller alinea --alinea-detector-edge 9)
add_test(NAME cli.alinea_run COMMAND ${RUN} --map lane_drop --demand 2500 --duration 300 --controller alinea --json)
set_tests_properties(cli.alinea_run PROPERTIES PASS_REGULAR_EXPRESSION "\"controller\": \"alinea\"")
# The staggered meter and the breakdown figures of fastsim-eval (issue 46, docs/lane_drop_room.md).
add_test(NAME cli.stagger_defaults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/stagger_defaults.sh ${EVAL})
add_test(NAME cli.stagger_bad_offsets COMMAND ${EXPECT_ERROR} "2 offsets for a light of 4 links" ${EVAL} --map lane_drop --controller stagger --stagger-offsets 0,0.5)
add_test(NAME cli.stagger_eval COMMAND ${EVAL} --map lane_drop --controller stagger --stagger-pair-choice --stagger-guard-speed 14 --stagger-guard-release 17 --demand 2500 --episodes 1 --episode-duration 300 --json)
set_tests_properties(cli.stagger_eval PROPERTIES PASS_REGULAR_EXPRESSION "\"breakdown_free_outflow_vph\"")
# The AV hold rule (issue 19's room for AV control without learning).
add_test(NAME cli.av_hold_bad_edge COMMAND ${EXPECT_ERROR} "--hold-edge: map lane_drop has no edge '9'" ${EVAL} --map lane_drop --controller av-hold --hold-edge 9)
add_test(NAME cli.av_hold_eval COMMAND ${EVAL} --map lane_drop --controller av-hold --demand 2500 --episodes 1 --episode-duration 300 --json)
set_tests_properties(cli.av_hold_eval PROPERTIES PASS_REGULAR_EXPRESSION "\"av_hold\"")
add_test(NAME cli.alinea_sweep_reproducible COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_reproducible.sh ${CMAKE_BINARY_DIR})
add_test(NAME cli.outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/outputs.sh ${RUN} ${EVAL})
# The HTML replay in headless chromium (skipped, exit 77, where chromium is not installed).
add_test(NAME cli.replay_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_browser.sh ${RUN} ${EVAL})
set_tests_properties(cli.replay_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200)
add_test(NAME cli.soak_short COMMAND $<TARGET_FILE:fastsim-soak> --vehicle-steps 200000 --seed 3)
set_tests_properties(cli.soak_short PROPERTIES PASS_REGULAR_EXPRESSION " 0 invariant violations")
add_test(NAME cli.train_then_eval COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_then_eval.sh ${TRAIN} ${EVAL})
add_test(NAME cli.ppo_alone_defaults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/ppo_alone_defaults.sh ${TRAIN})
add_test(NAME cli.experiments COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/experiments.sh $<TARGET_FILE:fastsim-experiments>)
add_test(NAME cli.shipped_grids COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/shipped_grids.sh $<TARGET_FILE:fastsim-experiments>
         ${PROJECT_SOURCE_DIR}/experiments ${FASTSIM_MAPS_DIR})
add_test(NAME cli.sumo_noise_floor COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sumo_noise_floor.sh ${PROJECT_SOURCE_DIR}/scripts/sumo_noise_floor.py)
add_test(NAME cli.plot_ab COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_ab.sh ${PROJECT_SOURCE_DIR}/scripts/plot_ab.py)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "--demand")

# SUMO (label "sumo"): a short validation against SUMO through libsumo; skipped (77) without SUMO.
add_test(NAME sumo.validate_short COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/validate_against_sumo.sh
         $<TARGET_FILE:validate-against-sumo>)
set_tests_properties(sumo.validate_short PROPERTIES LABELS sumo SKIP_RETURN_CODE 77 TIMEOUT 600)
# A trained policy driving the AVs in both simulators (issue 21).
add_test(NAME sumo.policy COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/policy_in_sumo.sh
         $<TARGET_FILE:validate-against-sumo> ${TRAIN})
set_tests_properties(sumo.policy PROPERTIES LABELS sumo SKIP_RETURN_CODE 77 TIMEOUT 600)
# The staggered meter in both simulators, SUMO's light against fastsim's (issue 46).
add_test(NAME sumo.commanded_change COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/commanded_change_sumo.py
         $<TARGET_FILE:fastsim-run> ${PROJECT_SOURCE_DIR}/maps)
set_tests_properties(sumo.commanded_change PROPERTIES LABELS sumo SKIP_RETURN_CODE 77 TIMEOUT 120)

add_test(NAME sumo.stagger COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/stagger_in_sumo.sh $<TARGET_FILE:validate-against-sumo>)
set_tests_properties(sumo.stagger PROPERTIES LABELS sumo SKIP_RETURN_CODE 77 TIMEOUT 600)
# The breakdown detector in both simulators, side by side in breakdown.md.
add_test(NAME sumo.breakdown COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/breakdown_in_sumo.sh $<TARGET_FILE:validate-against-sumo>)
set_tests_properties(sumo.breakdown PROPERTIES LABELS sumo SKIP_RETURN_CODE 77 TIMEOUT 300)
if(FASTSIM_SANITIZE)
  # libsumo (not instrumented) keeps process-wide singletons until exit: not leaks of ours.
  set_tests_properties(sumo.validate_short sumo.policy sumo.stagger sumo.breakdown PROPERTIES ENVIRONMENT
                       "ASAN_OPTIONS=detect_leaks=0")
endif()

# Tests are hermetic: their files live in a fresh directory of their own that they remove.
add_test(NAME cli.tests_hermetic COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/hermetic.sh $<TARGET_FILE:fastsim_tests>)

# Runs that could not be used or continued, numbers without bounds, unchecked outputs, no-ops.
add_test(NAME cli.run_checks COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_checks.sh ${TRAIN} ${EVAL})
add_test(NAME cli.outputs_checked COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/outputs_checked.sh ${RUN} ${EVAL}
         $<TARGET_FILE:fastsim-bench> $<TARGET_FILE:fastsim-experiments>)
add_test(NAME cli.run_threads_bound COMMAND ${EXPECT_ERROR} "--threads: must be an integer in [0, 256], got '100000'"
         ${RUN} --map lane_drop --demand 100 --threads 100000)
foreach(prog IN ITEMS fastsim-train fastsim-eval fastsim-soak)
  add_test(NAME cli.threads_bound_${prog} COMMAND ${EXPECT_ERROR} "--threads: must be an integer in [0, 256], got '100000'"
           $<TARGET_FILE:${prog}> --threads 100000)
endforeach()
add_test(NAME cli.eval_demand_inf COMMAND ${EXPECT_ERROR} "--demand: 'inf' is not a positive rate" ${EVAL} --map lane_drop --demand inf)
add_test(NAME cli.eval_demand_huge COMMAND ${EXPECT_ERROR} "--demand: 1e308 veh/h is outside [1, 20000]" ${EVAL} --map lane_drop --demand 1e308)
add_test(NAME cli.eval_demand_too_many COMMAND ${EXPECT_ERROR} "--demand: 1e7 veh/h is outside [1, 20000]" ${EVAL} --map lane_drop --demand 1e7)
add_test(NAME cli.eval_demand_tiny COMMAND ${EXPECT_ERROR} "--demand: 1e-300 veh/h is outside [1, 20000]" ${EVAL} --map lane_drop --demand 1e-300)
add_test(NAME cli.eval_demand_empty COMMAND ${EXPECT_ERROR} "--demand: '' is not a positive rate" ${EVAL} --map lane_drop --demand "")
add_test(NAME cli.run_demand_huge COMMAND ${EXPECT_ERROR} "--demand: must be a finite number in [0, 20000], got '1e7'" ${RUN} --map lane_drop --demand 1e7)
add_test(NAME cli.train_seed_beyond_64_bits COMMAND ${EXPECT_ERROR} "--seed: must be an integer in [0, 18446744073709551615], got '18446744073709551616'"
         ${TRAIN} --seed 18446744073709551616)
add_test(NAME cli.run_seed_beyond_64_bits COMMAND ${EXPECT_ERROR} "--seed: must be an integer in [0, 18446744073709551615]"
         ${RUN} --map lane_drop --demand 100 --seed 1e30)
add_test(NAME cli.bench_duration_huge COMMAND ${EXPECT_ERROR} "--duration: must be a finite number in [1, 86400], got '1e308'"
         $<TARGET_FILE:fastsim-bench> --duration 1e308)
add_test(NAME cli.train_samples_bound COMMAND ${EXPECT_ERROR} "samples per iteration) must be at most 32768"
         ${TRAIN} --envs 1024 --steps 1000000 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.train_width_bound COMMAND ${EXPECT_ERROR} "--d must be at most 256, got 4096"
         ${TRAIN} --d 4096 --out ${CMAKE_CURRENT_BINARY_DIR}/never_written)
add_test(NAME cli.eval_rule_without_avs COMMAND ${EXPECT_ERROR} "--av-share 0: --controller av-hold drives the AVs"
         ${EVAL} --map lane_drop --controller av-hold --av-share 0)

# One trainer per run directory, one runner per job; a job is done only with its own whole results.
add_test(NAME cli.locks COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/locks.sh ${TRAIN} $<TARGET_FILE:fastsim-experiments>)
set_tests_properties(cli.locks PROPERTIES TIMEOUT 600)
add_test(NAME cli.grid_jobs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/grid_jobs.sh $<TARGET_FILE:fastsim-experiments>)
add_test(NAME cli.experiments_job_negative COMMAND ${EXPECT_ERROR} "--job: must be an integer in [0, 1000000000], got '-1'"
         $<TARGET_FILE:fastsim-experiments> run ${PROJECT_SOURCE_DIR}/experiments/quick.toml --job -1)
add_test(NAME cli.experiments_job_empty COMMAND ${EXPECT_ERROR} "--job: must be an integer in [0, 1000000000], got ''"
         $<TARGET_FILE:fastsim-experiments> run ${PROJECT_SOURCE_DIR}/experiments/quick.toml --job "")

# Python (label "python"): pytest of the fastsim module (python/) and the PyTorch example; skipped (77)
# with the reason where pybind11, numpy, pytest or torch are missing.
add_test(NAME python.pytest COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.sh ${CMAKE_BINARY_DIR}/python
         ${PROJECT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 300
                     ENVIRONMENT "FASTSIM_TRAIN=$<TARGET_FILE:fastsim-train>;FASTSIM_RUN=$<TARGET_FILE:fastsim-run>;OMP_NUM_THREADS=1")
