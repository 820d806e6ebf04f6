// fastsim-eval: a trained policy (or no control) on the fixed evaluation episodes; metrics of §8.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <vector>

#include "control/meter.hpp"
#include "control/stagger_meter.hpp"
#include "examples/alinea_options.hpp"
#include "examples/av_rule_options.hpp"
#include "examples/breakdown_json.hpp"
#include "examples/stagger_options.hpp"
#include "examples/cli_common.hpp"
#include "examples/metrics_json.hpp"
#include "examples/replay_options.hpp"
#include "rl/ppo/loaded_policy.hpp"
#include "rl/ppo/evaluate.hpp"
#include "rl/ppo/train_config.hpp"
#include "rl/replay_tags.hpp"
#include "sim/common/atomic_file.hpp"
#include "sim/net/scenario.hpp"

using namespace fastsim;
using namespace fastsim::rl;

namespace {

// --controller's choices: the policies, the signals and every hand-written AV rule.
std::vector<std::string> controller_names() {
  std::vector<std::string> n = {"policy", "nc", "alinea", "cvtsc", "stagger"};
  for (const std::string& r : av_rule_names()) n.push_back(r);
  return n;
}

// One FCD file per rate: the path as given for one rate, FILE-<rate>.xml for several.
std::string fcd_path_for(const std::string& path, double rate, size_t rates) {
  if (path.empty() || rates == 1) return path;
  const std::string tag = "-" + std::to_string(static_cast<long long>(std::llround(rate)));
  const size_t dot = path.rfind('.');
  const size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + tag;
  return path.substr(0, dot) + tag + path.substr(dot);
}

// What a replay calls the controller of a run.
std::string replay_label(const std::string& controller, const std::string& checkpoint, bool sample) {
  if (controller == "nc") return "no control";
  if (controller == "alinea") return "ALINEA";
  if (controller == "policy") return "policy " + checkpoint + (sample ? " (sampled)" : " (greedy)");
  return controller + " rule";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluate a trained policy (policy.bin or checkpoint.bin) or the no-control baseline on the 20\n"
      "fixed evaluation episodes of each input rate: throughput, T_wait, travel times, outflow.\n"
      "through %: vehicles that left / vehicles scheduled to enter, over the whole episodes; flow %: the\n"
      "paper's \"ratio of output to input traffic flow\", exits / scheduled entries, both counted after the\n"
      "warm-up (min(300 s, duration / 4)) to the end, summed over the episodes (it can pass 100).",
      "fastsim-eval"};
  std::string checkpoint, map_name, controller, dir, demand_list, car_follow;
  int episodes = 20, threads = 0;
  double duration_s = EpisodeSetConfig{}.duration_s;
  double av_share = -1.0, obs_range = -1.0;
  bool json = false, sample = false;
  std::string json_out;
  std::string conservative, speed_actions;
  app.add_option("--checkpoint", checkpoint, "Policy or checkpoint file written by fastsim-train");
  app.add_option("--map", map_name, "Map (default: the map the policy was trained on)");
  app.add_option("--demand", demand_list, "Comma-separated input rates, veh/h (default: the map's four rates)");
  app.add_option("--controller", controller,
                 "policy (needs --checkpoint), nc (no control), alinea (ALINEA meters the map's meter light) or "
                 "a hand-written AV rule, no learning: av-hold (the activated AVs on --hold-edge stop while "
                 "--hold-density-edge is dense) or av-yield (activated AVs on a priority approach stop for the "
                 "vehicles they see waiting to cross or join their stream) or av-merge (activated AVs request the lane to "
                 "their left wherever their route continues there: the conservative study's rule) or av-stagger (--controller stagger's "
                 "schedule as a virtual signal for the activated AVs after the meter light: each stops until its lane's green); "
                 "cvtsc: a policy of fastsim-train "
                 "--controller cvtsc (virtual signals per movement that only AVs obey; --checkpoint); "
                 "signal-yield: the yield rule as virtual signals (a movement stops its AVs while someone waits "
                 "to cross or join it, --yield-max-hold, --yield-waiting; 80 % AVs unless --av-share); stagger: "
                 "each lane's green at its own offset in a fixed 7 s cycle, the pair choice with spare slots and a guard (its defaults, "
                 "not the ALINEA and --stagger-* ones shown: docs/lane_drop_room.md)")
      ->check(CLI::IsMember(controller_names()));
  AvRuleSpec rule;
  add_av_rule_options(app, rule);
  const AvHoldParams& hold = rule.hold;
  const AvYieldParams& yield = rule.yield;
  AlineaOptions alinea;
  add_alinea_options(app, alinea);
  control::StaggerParams stagger;  // its rate: the ALINEA options'
  add_stagger_options(app, stagger);
  BreakdownParams breakdown;
  add_breakdown_options(app, breakdown);
  app.add_option("--episodes", episodes, "Evaluation episodes per rate (at most 20)")->capture_default_str();
  std::string split = "eval";
  app.add_option("--split", split,
                 "eval: the fixed evaluation episodes; train: the first --episodes training episodes of each rate "
                 "(for choosing a controller's parameters without touching the evaluation episodes)")
      ->check(CLI::IsMember({"eval", "train"}))
      ->capture_default_str();
  app.add_option("--episode-duration", duration_s,
                 "Seconds per evaluation episode (SPEC 4's evaluation set: 1200, whatever the policy trained on)")
      ->check(number_within(1, kMaxDurationS))
      ->capture_default_str();
  app.add_option("--av-share", av_share, "AV share (default: the policy's, or 0.2)");
  app.add_option("--obs-range", obs_range, "Observation range, m (default: the policy's)");
  app.add_option("--speed-actions", speed_actions,
                 "limit or driver: what the AVs' speed actions multiply (default: the policy's, or driver; see "
                 "fastsim-train --help)")
      ->check(CLI::IsMember({"limit", "driver"}));
  app.add_option("--conservative-avs", conservative,
                 "yes: the AVs are the conservative type of SPEC 5, no: the default AV type (default: the policy's, "
                 "or no)")
      ->check(CLI::IsMember({"yes", "no"}));
  app.add_option("--cf", car_follow, "Car-following model: krauss or idm (default: the policy's, or krauss)")
      ->check(CLI::IsMember({"idm", "krauss"}));
  app.add_flag("--sample", sample,
               "Sample the policy's actions (each episode's own random stream) instead of taking the most "
               "probable one (greedy, the default)");
  app.add_flag("--json", json, "Print JSON (one object per rate) instead of a table");
  app.add_option("--json-out", json_out,
                 "Also write the JSON to this file, atomically (written whole once every rate is evaluated, or not at "
                 "all)");
  FcdRequest fcd;
  app.add_option("--fcd-out", fcd.path,
                 "Write the trajectories of one evaluation episode per rate as SUMO FCD XML (AVs as vType av), "
                 "with the controller driving; several rates: FILE-<rate>.xml");
  app.add_option("--fcd-episode", fcd.episode, "Which episode --fcd-out and --replay write (0 = the first)")
      ->capture_default_str();
  ReplayOptions replay;
  add_replay_options(app, replay, "one evaluation episode per rate (--fcd-episode; several rates: FILE-<rate>.html)",
                     true);
  app.add_option("--threads", threads, "OpenMP threads (0 = all cores)")->check(thread_count());
  app.add_option("--maps-dir", dir, "Directory holding the maps");
  return run_cli(app, argc, argv, [&]() {
    if (threads > 0) omp_set_num_threads(threads);
    if (controller.empty()) controller = checkpoint.empty() ? "nc" : "policy";
    if (controller == "policy" && checkpoint.empty()) throw InputError("--controller policy needs --checkpoint FILE");
    if ((controller == "alinea" || controller == "stagger" || is_av_rule(controller)) && !checkpoint.empty())
      throw InputError("--controller " + controller + " runs without a policy; leave out --checkpoint");
    LoadedPolicy loaded;
    if (!checkpoint.empty()) {
      loaded = load_policy(checkpoint);
      if (map_name.empty()) map_name = loaded.run.map;
    }
    if (controller == "cvtsc") {  // a policy, of virtual signals
      if (checkpoint.empty()) throw InputError("--controller cvtsc needs --checkpoint FILE (fastsim-train --controller cvtsc)");
      if (!loaded.run.env.virtual_signals)
        throw InputError(checkpoint + ": a policy of AVs, not of virtual signals (use --controller policy)");
      controller = "policy";
    }
    const TrainConfig& run = loaded.run;
    if (map_name.empty()) throw InputError("give --map (or --checkpoint of a policy trained on one)");
    EnvConfig env = run.env;
    env.episodes.duration_s = duration_s;
    if (checkpoint.empty()) env.av_share = controller == "signal-yield" ? 0.8 : 0.2;  // SPEC 8: ITSC at 80 %
    if (controller == "signal-yield") env.virtual_signals = true;
    if (app.count("--av-share")) {
      if (!(av_share >= 0 && av_share <= 1)) throw InputError("--av-share must be within [0, 1]");
      env.av_share = av_share;
    }
    if (app.count("--obs-range")) {
      if (!(obs_range > 0 && std::isfinite(obs_range))) throw InputError("--obs-range must be a finite number > 0");
      env.obs_range_m = obs_range;
    }
    if (!car_follow.empty()) env.sim.car_follow = parse_car_follow(car_follow);
    if (!conservative.empty()) env.conservative_avs = conservative == "yes";
    if (!speed_actions.empty())
      env.speed_reference = speed_actions == "driver" ? SpeedReference::Driver : SpeedReference::Limit;
    if (!(env.av_share >= 0 && env.av_share <= 1)) throw InputError("--av-share must be within [0, 1]");
    if (controller != "nc" && controller != "alinea" && !(env.av_share > 0))
      throw InputError("--av-share 0: --controller " + controller +
                       " drives the AVs, and there would be none (no control is --controller nc)");
    const rl::RlMap map = rl::load_rl_map(map_name, maps_dir(dir));
    const RouteTable routes = build_route_table(map.net, map.scenario);
    std::vector<double> demands;
    if (app.count("--demand") == 0) {
      demands = map.scenario.demand_levels_vph;
    } else {
      // The rates fastsim-run accepts, from 1 veh/h (a smaller one is no traffic at all).
      for (size_t start = 0;;) {  // every field, the empty ones too ('' is no rate, not the defaults)
        const size_t comma = demand_list.find(',', start);
        const std::string tok = demand_list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        double d = 0.0;
        if (!parse_finite(tok, &d) || !(d > 0)) throw InputError("--demand: '" + tok + "' is not a positive rate");
        if (!(d >= 1 && d <= kMaxDemandVph))
          throw InputError("--demand: " + tok + " veh/h is outside [1, " +
                           std::to_string(static_cast<int>(kMaxDemandVph)) + "]");
        demands.push_back(d);
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    }
    PolicyRef policy;
    if (controller == "policy") policy = {loaded.model.get(), loaded.params.data(), sample};
    if (sample && controller != "policy") throw InputError("--sample needs a policy (--checkpoint)");
    MeterRef meter;
    if (controller == "alinea") {
      meter = {&alinea.params, alinea.detector_edge, alinea.detector_pos_m, nullptr};
      control::AlineaMeter check(map, alinea.params, env.sim.step_length_s, alinea.detector_edge, alinea.detector_pos_m);  // errors now
    }
    if (controller == "stagger") {
      apply_stagger_defaults(app, alinea.params, stagger);
      stagger.rate = alinea.params;
      meter = {&alinea.params, alinea.detector_edge, alinea.detector_pos_m, &stagger};
      control::StaggerMeter check(map, stagger, env.sim.step_length_s, alinea.detector_edge,
                                  alinea.detector_pos_m);  // errors now
    }
    const bool rule_drives = is_av_rule(controller);
    if (rule_drives) {
      rule.name = controller;
      make_av_rule(map, rule);  // errors now
    }
    const bool shows_actions = controller == "policy" || rule_drives;
    refuse_shared_outputs({{"--json-out", json_out}, {"--fcd-out", fcd.path}, {"--replay", replay.path}});
    check_one_file_each("--fcd-out", fcd.path, static_cast<int>(demands.size()), "--demand rates");
    check_one_file_each("--replay", replay.path, static_cast<int>(demands.size()), "--demand rates");
    if ((!fcd.path.empty() || !replay.path.empty()) && (fcd.episode < 0 || fcd.episode >= episodes))
      throw InputError("--fcd-episode must be within [0, " + std::to_string(episodes - 1) + "] (--episodes " +
                       std::to_string(episodes) + ")");
    if (!replay.compare.empty() && replay.path.empty()) throw InputError("--replay-compare needs --replay FILE.html");
    MeterRef compare_meter;
    if (replay.compare == "alinea") {
      compare_meter = {&alinea.params, alinea.detector_edge, alinea.detector_pos_m};
      control::AlineaMeter check(map, alinea.params, env.sim.step_length_s, alinea.detector_edge, alinea.detector_pos_m);
    }
    // Created now, so that an unwritable path fails before the evaluation runs.
    std::optional<AtomicFile> json_file;
    if (!json_out.empty()) json_file.emplace(json_out);
    std::vector<std::unique_ptr<AtomicFile>> replay_files;
    if (!replay.path.empty())
      for (double d : demands)
        replay_files.push_back(std::make_unique<AtomicFile>(fcd_path_for(replay.path, d, demands.size())));
    nlohmann::json out = nlohmann::json::array();
    if (!json)
      std::printf("%s%s on %s, %.0f %% AVs, %s, %d %s episodes of %.0f s per rate\n  %8s %10s %7s %9s %9s %9s %9s %9s %6s %6s %7s %8s%s\n",
                  controller == "nc"        ? "no control"
                  : controller == "alinea"  ? "ALINEA"
                  : controller == "stagger" ? "staggered meter"
                  : controller == "av-hold" ? ("AV hold rule (edge " + hold.hold_edge + " holds while edge " +
                                 hold.density_edge + " is dense)").c_str()
                  : controller == "av-yield" ? "AV yield rule"
                  : controller == "av-merge" ? "AV merge rule"
                  : controller == "av-stagger" ? "AV staggered meter"
                  : controller == "signal-yield" ? "virtual-signal yield rule"
                                            : checkpoint.c_str(),
                  controller != "policy" ? "" : (sample ? " (sampled actions)" : " (greedy actions)"), map_name.c_str(),
                  env.av_share * 100, car_follow_name(env.sim.car_follow), episodes, split == "eval" ? "evaluation" : "training", duration_s, "veh/h", "through %", "flow %", "T_wait s",
                  "tt q25", "tt med", "tt q75", "out veh/h", "coll", "brk %", "onset s", "free out",
                  !shows_actions ? "" : "   left right   v=0 v=.33 v=.66   v=1 (% of AV decisions)");
    for (size_t di = 0; di < demands.size(); ++di) {
      const double d = demands[di];
      ReplayRecorder recorder(map.net, replay_label(controller, checkpoint, sample));
      const EpisodeSplit episode_split = split == "eval" ? EpisodeSplit::Eval : EpisodeSplit::Train;
      const Evaluation ev = evaluate(map, routes, env, d, episodes, policy, meter, rule_drives ? &rule : nullptr,
                                     episode_split, {fcd_path_for(fcd.path, d, demands.size()), fcd.episode,
                                                     replay.path.empty() ? nullptr : &recorder}, breakdown);
      if (!replay.path.empty()) {
        // The compared controller drives the same episode: only that one (and those before it) runs.
        ReplayRecorder other(map.net, replay_label(replay.compare, "", false));
        if (!replay.compare.empty())
          evaluate(map, routes, env, d, fcd.episode + 1, {}, compare_meter, nullptr, episode_split,
                   {"", fcd.episode, &other});
        ReplayDocument doc{replay_title(map_name, d, (split == "eval" ? "evaluation" : "training") +
                                                         std::string(" episode ") + std::to_string(fcd.episode),
                                        env.av_share),
                           rl::replay_action_legend(), {&recorder.run()}};
        if (!replay.compare.empty()) doc.runs.push_back(&other.run());
        write_replay_file(*replay_files[di], map.net, doc);
      }
      const Metrics& m = ev.metrics;
      static const char* const kActionNames[kActions] = {"left", "right", "speed_0", "speed_033", "speed_066",
                                                         "speed_1"};
      nlohmann::json shares = nlohmann::json::object();
      for (int a = 0; a < kActions; ++a)
        shares[kActionNames[a]] = ev.decisions() > 0 ? static_cast<double>(ev.action_counts[a]) / ev.decisions() : 0.0;
      nlohmann::json j = {{"map", map_name},
                          {"controller", controller},
                          {"demand_vph", d},
                          {"episodes", episodes},
                          {"split", split},
                          {"episode_duration_s", duration_s},
                          {"av_share", env.av_share},
                          {"conservative_avs", env.conservative_avs},
                          {"obs_range_m", env.obs_range_m},
                          {"speed_actions", env.speed_reference == SpeedReference::Driver ? "driver" : "limit"},
                          {"car_follow_model", car_follow_name(env.sim.car_follow)},
                          {"throughput_pct", m.throughput_pct},
                          {"flow_ratio_pct", m.flow_ratio_pct},
                          {"flow_window_s", {outflow_warmup_s(duration_s), duration_s}},
                          {"t_wait_s", m.t_wait_s},
                          {"travel_time_median_s", m.travel_time_s.median},
                          {"travel_time_q25_s", m.travel_time_s.q25},
                          {"travel_time_q75_s", m.travel_time_s.q75},
                          {"outflow_vph", m.outflow_vph},
                          {"mean_speed_mps", m.mean_speed_mps},
                          {"collisions", m.collisions},
                          {"groups", groups_json(m)}};
      if (!map.scenario.bottlenecks.empty()) j["breakdown"] = breakdown_json(ev.breakdowns, map.scenario, breakdown);
      if (controller == "stagger")
        j["stagger"] = {{"offsets", stagger.offsets},
                        {"pair_choice", stagger.pair_choice},
                        {"spare_slots", stagger.spare_slots},
                        {"queue_zone_m", stagger.queue_zone_m},
                        {"guard_speed_mps", stagger.guard_speed_mps},
                        {"guard_release_mps", stagger.guard_release_mps},
                        {"guard_cycle_s", stagger.guard_cycle_s}};
      if (controller == "alinea" || controller == "stagger") {
        const control::AlineaParams& p = alinea.params;
        j["alinea"] = {{"gain_vph", p.gain_vph},
                       {"target_occupancy_pct", p.target_occupancy_pct},
                       {"green_s", p.green_s},
                       {"yellow_s", p.yellow_s},
                       {"released_per_green", p.released_per_green},
                       {"min_cycle_s", p.min_cycle_s},
                       {"max_cycle_s", p.max_cycle_s},
                       {"initial_rate_vph", p.initial_rate_vph},
                       {"detector_edge", control::check_meter_edge(map, alinea.detector_edge)},
                       {"detector_pos_m", alinea.detector_pos_m < 0 ? map.scenario.meter.detector_pos_m
                                                                    : alinea.detector_pos_m}};
      }
      if (controller == "av-hold")
        j["av_hold"] = {{"hold_edge", hold.hold_edge}, {"density_edge", hold.density_edge}, {"on", hold.on},
                        {"off", hold.off}, {"seen", hold.seen}, {"follow", hold.follow}, {"action_share", shares}};
      if (controller == "av-merge") j["av_merge"] = {{"action_share", shares}};
      if (controller == "av-yield" || controller == "signal-yield")
        j["av_yield"] = {{"within_m", yield.within_m}, {"max_hold_s", yield.max_hold_s},
                         {"waiting_s", yield.waiting_s}, {"action_share", shares}};
      if (controller == "policy") {
        j["checkpoint"] = checkpoint;
        j["variant"] = run.env.virtual_signals                              ? "cvtsc"
                       : loaded.model_config.variant == nn::ActorVariant::DVC ? "dvc"
                                                                               : "cvc";
        j["seed"] = run.seed;
        j["actions"] = sample ? "sampled" : "greedy";
        j["av_decisions"] = ev.decisions();
        j["action_share"] = shares;
      }
      if (shows_actions) {
        // Per edge the deciding AV was on: how many decisions, the share of each action, and the mean
        // speed cap (fraction of the limit) over its speed actions.
        nlohmann::json zones = nlohmann::json::object();
        for (const auto& [edge, c] : ev.action_counts_by_edge) {
          long long n = 0, n_speed = 0;
          double cap = 0.0;
          for (int a = 0; a < kActions; ++a) n += c[a];
          for (int k = 0; k < 4; ++k) {
            n_speed += c[kFirstSpeedAction + k];
            cap += kSpeedActionFractions[k] * c[kFirstSpeedAction + k];
          }
          nlohmann::json share = nlohmann::json::object();
          for (int a = 0; a < kActions; ++a) share[kActionNames[a]] = n > 0 ? static_cast<double>(c[a]) / n : 0.0;
          zones[edge] = {{"decisions", n},
                         {"action_share", share},
                         {"mean_speed_cap", n_speed > 0 ? nlohmann::json(cap / n_speed) : nlohmann::json(nullptr)}};
        }
        j["actions_by_edge"] = zones;
      }
      out.push_back(j);
      if (!json) {
        const BreakdownSummary b = summarize_breakdowns(ev.breakdowns);
        std::printf("  %8.0f %10.1f %7.1f %9.1f %9.1f %9.1f %9.1f %9.0f %6lld %6.0f %7.0f %8.0f", d, m.throughput_pct,
                    m.flow_ratio_pct, m.t_wait_s, m.travel_time_s.q25, m.travel_time_s.median, m.travel_time_s.q75, m.outflow_vph,
                    m.collisions, 100.0 * b.fraction, b.mean_onset_s, b.free_outflow_vph);
        if (shows_actions)
          for (int a = 0; a < kActions; ++a)
            std::printf(" %5.1f", ev.decisions() > 0 ? 100.0 * ev.action_counts[a] / ev.decisions() : 0.0);
        std::printf("\n");
      }
    }
    if (!json)
      std::printf("  through %%: vehicles that left / vehicles scheduled; flow %%: exits / scheduled entries in (%.0f, %.0f] s "
                  "(the paper's ratio of output to input flow)\n",
                  outflow_warmup_s(duration_s), duration_s);
    if (json) std::printf("%s\n", out.dump(2).c_str());
    if (json_file) {
      json_file->stream() << out.dump(2) << "\n";
      json_file->commit();
    }
    return 0;
  });
}
