// fastsim-train: PPO training of the attention actor-critic on a map (SPEC §6-§7).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "examples/av_rule_options.hpp"
#include "examples/cli_common.hpp"
#include "rl/nn/checkpoint.hpp"
#include "rl/ppo/ppo_alone_defaults.hpp"
#include "rl/ppo/trainer.hpp"
#include "sim/common/dir_lock.hpp"
#include "sim/net/scenario.hpp"

using namespace fastsim;
using namespace fastsim::rl;

namespace {

std::vector<std::string> teacher_names() {
  std::vector<std::string> n = {"none"};
  for (const std::string& r : av_rule_names()) n.push_back(r);
  return n;
}

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string duration_text(double s) {
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "PPO training of the attention actor-critic (DVC or CVC) that drives the activated AVs of a map.\n"
      "Writes run.json, train.csv, checkpoint.bin (every few iterations, where all episodes have just\n"
      "ended, or with --stagger-starts with the running episodes' actions) and policy.bin into the run\n"
      "directory; --resume continues a run exactly.\n"
      "Exit status 3: the collapse guard stopped the run (the policy made the training episodes' traffic\n"
      "much worse than no control); the message names the last good checkpoint.",
      "fastsim-train"};
  // A repeated option takes its last value, so that scripts can pass defaults and users override them.
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  TrainConfig c;
  std::string speed_actions = "driver";
  std::string variant = "dvc", reward_form = "per_vehicle", out, resume, dir, car_follow = "krauss", ratio = "per_av";
  std::string guard = "on", controller = "avs";
  int threads = 0;
  app.add_option("--map", c.map, "Map to train on")->capture_default_str();
  app.add_option("--av-share", c.env.av_share, "Fraction of vehicles that are AVs, in (0, 1]")->capture_default_str();
  app.add_flag("--conservative-avs", c.env.conservative_avs, "AVs are the conservative type of SPEC 5");
  app.add_option("--obs-range", c.env.obs_range_m, "Observation range of an AV, m (100 or 50 in the paper)")
      ->capture_default_str();
  app.add_option("--variant", variant, "Actor: dvc (decentralised) or cvc (centralised)")
      ->check(CLI::IsMember({"dvc", "cvc"}))
      ->capture_default_str();
  app.add_option("--controller", controller,
                 "avs: the policy drives the activated AVs (SPEC 5); cvtsc: courteous virtual traffic signals "
                 "(SPEC 8's ITSC at the intersections): the policy, centralised (cvc) with full observability, "
                 "sets a go / stop signal per movement of the junction that only AVs obey (default --av-share 0.8; "
                 "without a teacher also --init-full-speed-prob 0.7 --persist 0.9)")
      ->check(CLI::IsMember({"avs", "cvtsc"}))
      ->capture_default_str();
  app.add_option("--seed", c.seed, "Random seed (paper: 8715736, 21320071, 27631279, 38961730, 88104531)")
      ->check(seed_number())
      ->capture_default_str();
  app.add_option("--iterations", c.iterations,
                 "PPO iterations (each: rollout of envs x steps, then updates); default with a teacher 40, PPO alone: " +
                     ppo_alone_defaults_help());
  app.add_option("--envs", c.envs, "Environments stepped in parallel")->capture_default_str();
  app.add_option("--steps", c.steps, "Decisions (1 s each) per environment and iteration")->capture_default_str();
  app.add_option("--epochs", c.epochs, "Passes over each batch (PPO alone on the lane drop: 1)")->capture_default_str();
  app.add_option("--minibatches", c.minibatches, "Minibatches per epoch (PPO alone on the lane drop: 12)")
      ->capture_default_str();
  app.add_option("--lr", c.adam.lr, "Adam learning rate")->capture_default_str();
  app.add_option("--gamma", c.gamma, "Discount")->capture_default_str();
  app.add_option("--lambda", c.lambda, "GAE lambda")->capture_default_str();
  app.add_option("--clip", c.ppo.clip, "PPO clip range")->capture_default_str();
  app.add_option("--vf-coef", c.ppo.value_coef, "Value-loss coefficient")->capture_default_str();
  app.add_option("--ent-coef", c.ppo.entropy_coef, "Entropy coefficient")->capture_default_str();
  app.add_option("--persist", c.ppo.persist,
                 "Persistent exploration: while sampling, an AV keeps its previous action with this probability "
                 "(a stop then lasts 1 / (1 - p) s on average); PPO's ratios are of that mixture. Greedy evaluation "
                 "ignores it (PPO alone, without a teacher: 0.9)")
      ->capture_default_str();
  app.add_option("--lr-final", c.lr_final,
                 "Learning rate at the last of --iterations, linear from --lr (default: constant --lr; a resume with more "
                 "--iterations stretches the schedule)");
  app.add_option("--ent-coef-final", c.entropy_coef_final,
                 "Entropy coefficient at the last of --iterations, linear from --ent-coef (default: constant)");
  app.add_option("--kl-coef", c.ppo.kl_coef,
                 "KL penalty: adds this times each activated AV's KL(reference || policy) to PPO's loss (0: none)")
      ->capture_default_str();
  app.add_option("--kl-reference", c.kl_reference,
                 "The KL penalty's reference: rollout (the policy that sampled the batch, as RLlib's PPO) or student "
                 "(the policy the imitation of a --teacher ended with, fixed: fine-tuning that stays near it)")
      ->check(CLI::IsMember({"rollout", "student"}))
      ->capture_default_str();
  app.add_option("--kl-adapt-target", c.kl_adapt_target,
                 "Adapt --kl-coef as RLlib does after every iteration: x1.5 when the mean KL per AV exceeded twice "
                 "this target, x0.5 below half of it (RLlib's default: --kl-coef 0.2 --kl-adapt-target 0.01; 0: fixed)")
      ->capture_default_str();
  app.add_option("--kl-coef-final", c.kl_coef_final,
                 "KL coefficient at the last of --iterations, linear from --kl-coef at PPO's first iteration (after any "
                 "imitation; default: constant)");
  app.add_option("--max-grad-norm", c.adam.max_grad_norm, "Global gradient-norm clip")->capture_default_str();
  app.add_option("--ratio", ratio,
                 "PPO probability ratio: per_av (each activated AV's own ratio is clipped) or joint (the "
                 "product over all activated AVs, one clip per sample)")
      ->check(CLI::IsMember({"per_av", "joint"}))
      ->capture_default_str();
  app.add_flag("--value-norm,!--no-value-norm", c.value_norm,
               "The critic predicts returns normalised by their running mean and std (default on)");
  app.add_option("--target-kl", c.target_kl,
                 "Per-AV approx. KL from the rollout policy at which an iteration stops updating (at 1.5x); "
                 "0 = never")
      ->capture_default_str();
  app.add_option("--init-full-speed-prob", c.init_full_speed_prob,
                 "Initial probability of the full-speed action (0.95: the first policy drives almost like no control; "
                 "PPO alone, without a teacher: 0.7)")
      ->capture_default_str();
  std::string teacher = "none";
  app.add_option("--teacher", teacher,
                 "none, av-hold, av-yield, av-merge, av-stagger or (with --controller cvtsc) signal-yield: for the first --teacher-iterations the AVs drive by that hand-written "
                 "rule (the --hold-* or --yield-* options) and the actor learns to imitate it, the critic its "
                 "returns; PPO then starts from there. With no teacher iterations the rule only labels the states PPO reaches, "
                 "for diagnostics.csv (the advantage of stopping where the rule would stop)")
      ->check(CLI::IsMember(teacher_names()))
      ->capture_default_str();
  app.add_option("--teacher-iterations", c.teacher.iterations,
                 "Iterations of imitating the teacher while it drives, before PPO")
      ->capture_default_str();
  app.add_option("--teacher-relabel-iterations", c.teacher.relabel_iterations,
                 "Then iterations of imitation with the student driving and the teacher labelling its states "
                 "(DAgger), before PPO")
      ->capture_default_str();
  app.add_option("--teacher-select-episodes", c.teacher.select_episodes,
                 "At every checkpoint of the relabelling and of PPO (with or without a teacher), at the "
                 "relabelling's end and at the run's, evaluate the policy greedily on this many training episodes "
                 "per input rate next to no control (student_selection.csv); the imitation ends with the best "
                 "student so far, and policy.bin is the best policy of the run (0: the last iterate; PPO alone, "
                 "without a teacher: 2)")
      ->capture_default_str();
  app.add_option("--teacher-select-by", c.teacher.select_by,
                 "What makes a student the best: throughput (mean gain over no control across the rates, points) or "
                 "t_wait (mean cut of T_wait, the on-ramp's metric, in % of no control's)")
      ->check(CLI::IsMember({"throughput", "t_wait"}))
      ->capture_default_str();
  add_av_rule_options(app, c.teacher.rule);
  app.add_option("--collapse-guard", guard,
                 "on: stop when the training episodes' throughput stays below no control on the same episodes "
                 "by more than --collapse-margin for --collapse-patience rounds of episodes (PPO rounds only: not "
                 "armed while imitating a --teacher); policy.bin then holds the last checkpoint within the margin, or, "
                 "after --teacher-select-episodes, the better of it and the best student judged greedily on the "
                 "selection episodes; off: never")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--collapse-margin", c.collapse.margin_pct, "Collapse guard margin, throughput points")
      ->capture_default_str();
  app.add_option("--collapse-patience", c.collapse.patience, "Collapse guard patience, rounds of episodes")
      ->capture_default_str();
  app.add_option("--eta-b", c.env.eta_b, "Reward per released vehicle")->capture_default_str();
  app.add_option("--eta-a", c.env.eta_a,
                 "Reward per second of a released vehicle's travel time (PPO alone on the lane drop: 0)")
      ->capture_default_str();
  app.add_option("--reward-form", reward_form,
                 "per_vehicle: sum_i (eta_b + eta_a tau_i); paper: eta_b + eta_a sum_i tau_i")
      ->check(CLI::IsMember({"per_vehicle", "paper"}))
      ->capture_default_str();
  app.add_option("--speed-actions", speed_actions,
                 "What the speed actions' fractions multiply: limit (the lane's speed limit) or driver (the AV's own "
                 "allowed speed, the limit times its speedFactor; full speed is then no cap, as without control)")
      ->check(CLI::IsMember({"limit", "driver"}))
      ->capture_default_str();
  app.add_option("--cf", car_follow, "Car-following model: krauss (SUMO's default) or idm")
      ->check(CLI::IsMember({"idm", "krauss"}))
      ->capture_default_str();
  app.add_option("--episode-duration", c.env.episodes.duration_s, "Seconds per episode")->capture_default_str();
  app.add_option("--decision-interval", c.env.decision_interval_s,
                 "Seconds between the AVs' decisions (one env-step; a whole number of simulation steps, dividing "
                 "the episode)")
      ->check(number_within(0.1, 60))
      ->capture_default_str();
  app.add_option("--checkpoint-every", c.checkpoint_every,
                 "Iterations between checkpoints; x --steps must be a multiple of the episode length (any, with "
                 "--stagger-starts)")
      ->capture_default_str();
  app.add_flag("--stagger-starts", c.stagger_starts,
               "Environment b starts its first episode b / --envs of the way in (its AVs uncommanded until "
               "there): episodes end at different iterations, so every batch holds every phase of an episode; "
               "the collapse guard judges rounds of --envs episodes; --resume replays the running episodes' "
               "actions and continues exactly");
  app.add_option("--d", c.model.d, "Embedding size")->capture_default_str();
  app.add_option("--heads", c.model.heads, "Attention heads")->capture_default_str();
  app.add_option("--critic-d", c.model.critic_d,
                 "Critic width (0: --d; a narrower critic reads the embedding through a projection)")
      ->capture_default_str();
  app.add_option("--critic-ff", c.model.critic_ff, "Critic feed-forward size (0: the actor's)")->capture_default_str();
  app.add_option("--critic-heads", c.model.critic_heads, "Critic attention heads (0: --heads)")->capture_default_str();
  app.add_option("--out", out, "Run directory (default: runs/<map>-<variant>-<AV %>-<range>-s<seed>)")
      ->check(non_empty());
  app.add_option("--resume", resume, "Continue the run in this directory from its last checkpoint")
      ->check(non_empty());
  bool overwrite = false;
  app.add_flag("--overwrite", overwrite,
               "Start a new run in --out even if it holds one: its run.json, train.csv, checkpoints and policy "
               "are deleted first (without it a new run refuses such a directory)");
  app.add_option("--threads", threads, "OpenMP threads (0 = all cores)")->check(thread_count());
  app.add_option("--maps-dir", dir, "Directory holding the maps");
  return run_cli(app, argc, argv, [&]() {
    if (threads > 0) omp_set_num_threads(threads);
    const bool resuming = !resume.empty();
    if (resuming) {
      // The run continues as run.json describes it: another value would silently be ignored.
      for (const CLI::Option* o : app.get_options())
        if (o->count() > 0 && o->get_name() != "--resume" && o->get_name() != "--iterations" &&
            o->get_name() != "--threads" && o->get_name() != "--maps-dir")
          throw InputError(o->get_name() + ": --resume continues the run as " + resume +
                           "/run.json describes it; only --iterations, --threads and --maps-dir may be given");
      const std::string run_json = resume + "/run.json";
      std::ifstream in(run_json);
      if (!in) throw InputError(run_json + ": cannot open (is " + resume + " a run directory?)");
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(in);
      } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range (1e999)
        throw InputError(run_json + ": malformed JSON: " + e.what());
      }
      const int iterations = c.iterations;
      const bool iterations_given = app.count("--iterations") > 0;
      c = train_config_from_json(j, run_json);
      if (iterations_given) c.iterations = iterations;
      out = resume;
      if (!std::filesystem::exists(out + "/checkpoint.bin"))
        throw InputError(out + "/checkpoint.bin: no checkpoint to resume from");
      // Every learning setting of the checkpoint's own run, not only the sizes the trainer needs to
      // restore it: an edited run.json must not silently change the run it continues.
      const std::string ckpt_path = out + "/checkpoint.bin";
      const nn::Checkpoint ckpt = nn::load_checkpoint(ckpt_path);
      TrainConfig saved;
      try {
        saved = train_config_from_json(nlohmann::json::parse(std::string(ckpt.extra.begin(), ckpt.extra.end())).at("run"),
                                       ckpt_path);
      } catch (const nlohmann::json::exception& e) {
        throw InputError(ckpt_path + ": malformed trainer state: " + e.what());
      }
      if (const std::string diff = run_difference(saved, c); !diff.empty())
        throw InputError(run_json + " does not describe the run of " + ckpt_path + ": " + diff +
                         " (checkpoint vs run.json); restore run.json or start a new run");
    } else {
      if (controller == "cvtsc") {
        if (app.count("--variant") > 0 && variant != "cvc")
          throw InputError("--controller cvtsc is centralised: its actor is --variant cvc");
        variant = "cvc";
        c.env.virtual_signals = true;
        if (app.count("--av-share") == 0) c.env.av_share = 0.8;  // the paper's ITSC penetration
      }
      // PPO alone: the map's measured defaults (rl/ppo/ppo_alone_defaults.hpp) for what was not given;
      // with a teacher everything stays as the imitation recipes were measured.
      apply_ppo_alone_defaults(c, [&](const std::string& name) { return app.count(name) > 0; });
      c.model.variant = variant == "cvc" ? nn::ActorVariant::CVC : nn::ActorVariant::DVC;
      c.env.reward_form = reward_form == "paper" ? RewardForm::Paper : RewardForm::PerVehicle;
      c.env.speed_reference = speed_actions == "driver" ? SpeedReference::Driver : SpeedReference::Limit;
      c.env.sim.car_follow = parse_car_follow(car_follow);
      c.ppo.ratio = ratio == "joint" ? nn::RatioForm::Joint : nn::RatioForm::PerAv;
      c.collapse.on = guard == "on";
      c.teacher.rule.name = teacher == "none" ? "" : teacher;
      if (out.empty())
        out = "runs/" + c.map + "-" + (c.env.virtual_signals ? "cvtsc" : variant) + "-" + std::to_string(static_cast<int>(c.env.av_share * 100 + 0.5)) +
              "-" + std::to_string(static_cast<int>(c.env.obs_range_m)) + "-s" + std::to_string(c.seed);
    }
    validated(c);  // a run that would be refused neither locks, nor deletes, nor writes anything
    const rl::RlMap map = rl::load_rl_map(c.map, maps_dir(dir));
    const RouteTable routes = build_route_table(map.net, map.scenario);
    if (!c.teacher.rule.name.empty()) make_av_rule(map, c.teacher.rule);  // an unknown edge errors before any write
    // Held until the process ends (the OS releases it if the process dies): a second trainer on the
    // same directory would mix its run.json, checkpoints and train.csv with this one's.
    const bool new_dir = !std::filesystem::exists(out);
    const DirLock lock(out, "fastsim-train");
    // Every file a run writes: a new run never overwrites any of them unless told to.
    static const char* const kRunFiles[] = {"/run.json",   "/train.csv", "/checkpoint.bin", "/checkpoint-good.bin",
                                            "/policy.bin", "/student_selection.csv", "/student-best.bin",
                                            "/kl-reference.bin", "/diagnostics.csv"};
    if (!resuming && !overwrite)
      for (const char* f : kRunFiles)
        if (std::filesystem::exists(out + f))
          throw InputError(out + ": holds a run already (" + std::string(f + 1) + "); continue it with --resume " +
                           out + ", choose another --out, or replace it with --overwrite");
    if (overwrite && !resuming) {
      for (const char* f : kRunFiles) {
        std::error_code ec;
        std::filesystem::remove(out + f, ec);
        if (ec) throw InputError(out + f + ": cannot delete for --overwrite: " + ec.message());
      }
    }
    std::optional<Trainer> built;
    try {
      built.emplace(map, routes, c, out, resuming);
    } catch (const std::exception&) {
      // Refused by the environment (e.g. virtual signals on a map without an intersection): a
      // directory made only for the lock goes again, as if the run had never been asked for.
      if (new_dir) {
        std::error_code ec;
        std::filesystem::remove(out + "/lock", ec);
        std::filesystem::remove(out, ec);  // only if empty
      }
      throw;
    }
    Trainer& trainer = *built;
    if (resuming && trainer.iteration() > c.iterations)
      throw InputError("--iterations " + std::to_string(c.iterations) + ": " + out + " has done " +
                       std::to_string(trainer.iteration()) + " iterations already; give at least that many");
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr, "fastsim-train: %s %s, %d %% AVs, %.0f m range, seed %llu -> %s (%s %d/%d)\n", c.map.c_str(),
                 c.env.virtual_signals                   ? "CVTSC"
                 : c.model.variant == nn::ActorVariant::DVC ? "DVC"
                                                           : "CVC",
                 static_cast<int>(c.env.av_share * 100 + 0.5),
                 c.env.obs_range_m, static_cast<unsigned long long>(c.seed), out.c_str(),
                 resuming ? "resuming at iteration" : "iterations", trainer.iteration(), c.iterations);
    const RunOutcome outcome = trainer.run(
        [&](const IterationLog& log) {
          const double per_it = log.wall_s / std::max(1, log.iteration);
          const double left = per_it * (c.iterations - log.iteration);
          char tp[64] = "   -  ";
          if (log.episode_throughput_pct >= 0 && log.nc_throughput_pct >= 0)
            std::snprintf(tp, sizeof tp, "%5.1f %% (NC %5.1f %%)", log.episode_throughput_pct, log.nc_throughput_pct);
          else if (log.episode_throughput_pct >= 0)
            std::snprintf(tp, sizeof tp, "%5.1f %%", log.episode_throughput_pct);
          std::fprintf(stderr,
                       "iter %4d/%d  env-steps %8lld  %6.0f steps/s  reward/step %.4f  episodes %s  "
                       "entropy/AV %.3f  KL/AV %.4f  full speed %4.1f %%  left %s\n",
                       log.iteration, c.iterations, log.env_steps, log.env_steps_per_s, log.mean_reward, tp,
                       log.entropy_per_av, log.kl_per_av, 100.0 * log.action_share[kFullSpeedAction],
                       duration_text(left).c_str());
        },
        &g_stop);
    if (outcome == RunOutcome::Collapsed) {
      std::fprintf(stderr, "fastsim-train: %s\n", trainer.collapse_message().c_str());
      return 3;
    }
    if (trainer.best_student_iteration() >= 0 && trainer.iteration() >= c.teacher.total())
      std::fprintf(stderr, "fastsim-train: policy.bin is the selected policy of iteration %d (%+.1f %s greedily on the "
                   "selection episodes, student_selection.csv)\n",
                   trainer.best_student_iteration(), trainer.best_student_gain_pts(),
                   c.teacher.select_by == "t_wait" ? "% of no control's T_wait cut" : "points over no control");
    std::fprintf(stderr, "fastsim-train: %s after %d iterations; policy %s\n",
                 outcome == RunOutcome::Stopped ? "stopped" : "done", trainer.iteration(),
                 trainer.policy_path().c_str());
    return outcome == RunOutcome::Stopped ? 130 : 0;
  });
}
