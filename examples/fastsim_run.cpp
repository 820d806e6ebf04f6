// fastsim-run: simulate episodes of a map at a demand level and print the metrics of §8.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <memory>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/meter.hpp"
#include "control/stagger_meter.hpp"
#include "examples/alinea_options.hpp"
#include "examples/cli_common.hpp"
#include "examples/metrics_json.hpp"
#include "examples/stagger_options.hpp"
#include "examples/replay_options.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/traffic/episodes.hpp"
#include "sim/metrics/metrics.hpp"
#include "sim/io/rou_writer.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "sim/common/rng_streams.hpp"

using namespace fastsim;

namespace {

struct RunOptions {
  std::string map;
  double demand_vph = -1.0;
  uint64_t seed = 1;
  int episodes = 1;
  double duration_s = 1200.0;
  double av_share = 0.0;
  bool conservative_avs = false;
  double step_length_s = 1.0;
  std::string split = "eval";
  std::string fcd_out;
  std::string rou_out;
  ReplayOptions replay;
  bool json = false;
  std::string maps_dir;
  int threads = 0;
  std::string car_follow = "krauss";
  std::string controller = "nc";
  AlineaOptions alinea;
  control::StaggerParams stagger;  // its rate: the ALINEA options'
};

std::string path_for(const std::string& base, int episode, int episodes) {
  if (base.empty() || episodes == 1) return base;
  const auto dot = base.rfind('.');
  const std::string suffix = "_ep" + std::to_string(episode);
  return dot == std::string::npos ? base + suffix : base.substr(0, dot) + suffix + base.substr(dot);
}

nlohmann::json to_json(const RunOptions& o, const Metrics& m) {
  nlohmann::json j;
  j["version"] = "0.1.0";
  j["map"] = o.map;
  j["demand_vph"] = o.demand_vph;
  j["episodes"] = o.episodes;
  j["seed"] = o.seed;
  j["duration_s"] = o.duration_s;
  j["step_length_s"] = o.step_length_s;
  j["av_share"] = o.av_share;
  j["conservative_avs"] = o.conservative_avs;
  j["car_follow_model"] = o.car_follow;
  j["controller"] = o.controller;
  j["split"] = o.split;
  j["demand_model"] = o.split == "constant" ? "constant-rate Poisson arrivals per second and route"
                                            : "episode set of SPEC 4 (time-varying inflow, random route split)";
  j["scheduled"] = m.scheduled;
  j["released"] = m.released;
  j["waiting_at_end"] = m.waiting_at_end;
  j["on_road_at_end"] = m.on_road_at_end;
  j["throughput_pct"] = m.throughput_pct;
  j["flow_ratio_pct"] = m.flow_ratio_pct;
  j["flow_window_s"] = {outflow_warmup_s(o.duration_s), o.duration_s};
  j["outflow_vph"] = m.outflow_vph;
  j["outflow_warmup_s"] = outflow_warmup_s(o.duration_s);
  j["t_wait_s"] = m.t_wait_s;
  j["travel_time_median_s"] = m.travel_time_s.median;
  j["travel_time_q25_s"] = m.travel_time_s.q25;
  j["travel_time_q75_s"] = m.travel_time_s.q75;
  j["mean_speed_mps"] = m.mean_speed_mps;
  j["mean_delay_s"] = m.mean_delay_s;
  j["collisions"] = m.collisions;
  j["dead_end_overruns"] = m.dead_end_overruns;
  j["groups"] = groups_json(m);
  return j;
}

std::string levels_text(const Scenario& sc) {
  std::string t;
  for (double d : sc.demand_levels_vph) t += (t.empty() ? "" : ", ") + std::to_string(static_cast<int>(d));
  return t + " veh/h";
}

void print_table(const RunOptions& o, const Metrics& m) {
  std::printf("map %s, %s, demand %.0f veh/h, %d %s episode(s) of %.0f s, seed %llu, AV share %.2f%s, dt %.2f s, %s\n",
              o.map.c_str(), o.controller == "alinea" ? "ALINEA" : o.controller == "stagger" ? "staggered meter" : "no control", o.demand_vph, o.episodes, o.split.c_str(), o.duration_s,
              static_cast<unsigned long long>(o.seed), o.av_share, o.conservative_avs ? " (conservative)" : "",
              o.step_length_s, o.car_follow == "krauss" ? "Krauss" : "IDM");
  std::printf("  %-28s %10.1f %%  (%lld of %lld scheduled)\n", "throughput", m.throughput_pct, m.released, m.scheduled);
  std::printf("  %-28s %10.1f %%  (%lld exits / %lld scheduled in (%.0f, %.0f] s: the paper's reading)\n",
              "flow ratio", m.flow_ratio_pct, m.window_exits, m.window_scheduled, outflow_warmup_s(o.duration_s),
              o.duration_s);
  std::printf("  %-28s %10.0f veh/h (after %.0f s warm-up)\n", "outflow", m.outflow_vph,
              outflow_warmup_s(o.duration_s));
  std::printf("  %-28s %10.1f s  (q25 %.1f, q75 %.1f)\n", "travel time median", m.travel_time_s.median,
              m.travel_time_s.q25, m.travel_time_s.q75);
  std::printf("  %-28s %10.1f s  (%lld not released: %lld waiting at entry, %lld on road)\n", "T_wait", m.t_wait_s,
              m.waiting_at_end + m.on_road_at_end, m.waiting_at_end, m.on_road_at_end);
  std::printf("  %-28s %10.2f m/s\n", "mean speed", m.mean_speed_mps);
  std::printf("  %-28s %10.1f s\n", "mean delay", m.mean_delay_s);
  std::printf("  %-28s %10lld\n", "collisions", m.collisions);
  std::printf("  %-14s %9s %10s %8s %8s %8s\n", "group", "released", "through %", "q25 s", "median s", "q75 s");
  for (const auto& [g, t] : m.throughput_by_group_pct) {
    const auto it = m.travel_time_by_group_s.find(g);
    const Quartiles q = it == m.travel_time_by_group_s.end() ? Quartiles{} : it->second;
    std::printf("  %-14s %9d %10.1f %8.1f %8.1f %8.1f\n", g.c_str(), q.count, t, q.q25, q.median, q.q75);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Simulate episodes of a bottleneck map at a demand level and print the metrics\n"
      "(throughput, outflow, travel times per group, T_wait, mean speed, collisions). Throughput counts\n"
      "vehicles that left over vehicles scheduled to enter; the flow ratio (the paper's reading) counts exits\n"
      "over scheduled entries in the same window after the warm-up.",
      "fastsim-run"};
  RunOptions o;
  app.add_option("--map", o.map, "Map name: a folder of the maps directory (lane_drop, on_ramp, ...)")->required();
  app.add_option("--demand", o.demand_vph, "Total input flow over all entries, veh/h (>= 0)")
      ->required()
      ->check(number_within(0, kMaxDemandVph));
  app.add_option("--seed", o.seed, "Random seed; episode k uses the stream (seed, k)")
      ->check(seed_number())
      ->capture_default_str();
  app.add_option("--episodes", o.episodes, "Number of episodes, run in parallel (each holds a world in memory)")
      ->check(number_within(1, 10000))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "Seconds of arrivals and of simulation per episode")
      ->check(number_within(1e-9, kMaxDurationS))
      ->capture_default_str();
  app.add_option("--av-share", o.av_share, "Fraction of vehicles that are AVs, in [0, 1]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_flag("--conservative-avs", o.conservative_avs,
               "AVs are the conservative type (lcAssertive 0.1, lcSpeedGain 0, accel 2.0, decel 3.5)");
  app.add_option("--step-length", o.step_length_s, "Simulation step in seconds: 1, 0.5, 0.25 or 0.1")
      ->capture_default_str();
  app.add_option("--split", o.split,
                 "Episodes: eval (the fixed evaluation episodes of this input rate, at most 20), train (training\n"
                 "episodes of this input rate, which must be one of the map's levels) or constant (constant-rate\n"
                 "arrivals with the map's route shares)")
      ->check(CLI::IsMember({"eval", "train", "constant"}))
      ->capture_default_str();
  app.add_option("--export-rou", o.rou_out,
                 "Write the episodes as SUMO .rou.xml to this file (with several episodes: FILE_ep<k>.xml)");
  app.add_option("--fcd-out", o.fcd_out,
                 "Write trajectories as SUMO FCD XML to this file (with several episodes: FILE_ep<k>.xml)");
  add_replay_options(app, o.replay, "each episode (with several episodes: FILE_ep<k>.html)", false);
  app.add_option("--cf", o.car_follow, "Car-following model of every vehicle: krauss (SUMO's default) or idm")
      ->check(CLI::IsMember({"idm", "krauss"}))
      ->capture_default_str();
  app.add_option("--controller", o.controller,
                 "nc (no control), alinea (ALINEA meters the map's meter light) or stagger (each lane's green at its "
                 "own offset in a fixed 7 s cycle, the pair choice with spare slots and a guard: its defaults, not the ALINEA and "
                 "--stagger-* ones shown; docs/lane_drop_room.md)")
      ->check(CLI::IsMember({"nc", "alinea", "stagger"}))
      ->capture_default_str();
  add_alinea_options(app, o.alinea);
  add_stagger_options(app, o.stagger);
  app.add_flag("--json", o.json, "Print one JSON object instead of the table");
  app.add_option("--maps-dir", o.maps_dir,
                 "Directory holding the maps (default: $FASTSIM_MAPS_DIR or the source tree)");
  app.add_option("--threads", o.threads, "OpenMP threads for the episodes (0 = all cores)")
      ->check(thread_count());

  return run_cli(app, argc, argv, [&]() {
    check_step_length(o.step_length_s);
    if (o.controller == "stagger") apply_stagger_defaults(app, o.alinea.params, o.stagger);
    refuse_shared_outputs({{"--fcd-out", o.fcd_out}, {"--export-rou", o.rou_out}, {"--replay", o.replay.path}});
    check_one_file_each("--fcd-out", o.fcd_out, o.episodes, "--episodes");
    check_one_file_each("--export-rou", o.rou_out, o.episodes, "--episodes");
    check_one_file_each("--replay", o.replay.path, o.episodes, "--episodes");
    const Map map = load_map(o.map, maps_dir(o.maps_dir));
    const RouteTable routes = build_route_table(map.net, map.scenario);
    SimConfig cfg;
    cfg.step_length_s = o.step_length_s;
    cfg.car_follow = parse_car_follow(o.car_follow);
    if (o.threads > 0) omp_set_num_threads(o.threads);
    // The trips of every episode, drawn before the (parallel) runs.
    std::vector<std::vector<TripSpec>> trips(o.episodes);
    EpisodeSetConfig set;
    set.seed = o.seed;
    set.duration_s = o.duration_s;
    set.av_share = o.av_share;
    set.conservative_avs = o.conservative_avs;
    const Scenario& sc = map.scenario;
    for (int e = 0; e < o.episodes; ++e) {
      if (o.split == "constant") {
        Rng rng(o.seed, rng_streams::kConstantArrivalsBase + static_cast<uint64_t>(e));
        trips[e] = constant_demand(sc, {o.demand_vph, o.duration_s, o.av_share, o.conservative_avs}, rng);
      } else if (o.split == "eval") {
        generate_episode(sc, set, eval_episode(set, o.demand_vph, e), trips[e]);
      } else {
        const auto& levels = sc.demand_levels_vph;
        const auto it = std::find(levels.begin(), levels.end(), o.demand_vph);
        if (it == levels.end())
          throw InputError("training episodes have the map's input rates only; " + o.map + " has " + levels_text(sc));
        const int index = static_cast<int>(it - levels.begin()) + e * static_cast<int>(levels.size());
        generate_episode(sc, set, train_episode(sc, set, index), trips[e]);
      }
      if (!o.rou_out.empty())
        write_rou_xml(path_for(o.rou_out, e, o.episodes), sc, map.net, vehicle_types(cfg.car_follow), trips[e]);
    }
    std::vector<World> worlds;
    worlds.reserve(o.episodes);
    for (int e = 0; e < o.episodes; ++e) worlds.emplace_back(map.net, map.scenario, routes, cfg);
    std::vector<std::unique_ptr<StepHooks>> meters(o.episodes);
    if (o.controller == "stagger")
      for (auto& m : meters)
      {
        control::StaggerParams sp = o.stagger;
        sp.rate = o.alinea.params;
        m = std::make_unique<control::StaggerMeter>(map, sp, cfg.step_length_s, o.alinea.detector_edge,
                                                   o.alinea.detector_pos_m);
      }
    if (o.controller == "alinea")
      for (auto& m : meters)
        m = std::make_unique<control::AlineaMeter>(map, o.alinea.params, cfg.step_length_s, o.alinea.detector_edge,
                                                  o.alinea.detector_pos_m);
    std::vector<std::string> errors(o.episodes);
#pragma omp parallel for schedule(dynamic)
    for (int e = 0; e < o.episodes; ++e) {
      try {
        const std::string replay_path = path_for(o.replay.path, e, o.episodes);
        std::unique_ptr<AtomicFile> replay_file;
        if (!replay_path.empty()) replay_file = std::make_unique<AtomicFile>(replay_path);
        ReplayRecorder recorder(map.net, o.controller == "alinea" ? "ALINEA" : "no control");
        ReplayHooks replay_hooks(recorder, meters[e].get());
        run_trips(worlds[e], trips[e], o.duration_s, path_for(o.fcd_out, e, o.episodes), episode_rng_seed(o.seed, e),
                  replay_file ? static_cast<StepHooks*>(&replay_hooks) : meters[e].get());
        if (replay_file)
          write_replay_file(*replay_file, map.net,
                            {replay_title(o.map, o.demand_vph, o.split + " episode " + std::to_string(e), o.av_share),
                             replay_kind_legend(), {&recorder.run()}});
      } catch (const std::exception& ex) {
        errors[e] = ex.what();
      }
    }
    for (const std::string& err : errors)
      if (!err.empty()) throw InputError(err);
    MetricsAccumulator acc;
    for (const World& w : worlds) acc.add(w, o.duration_s);
    const Metrics m = acc.result();
    if (o.json)
      std::printf("%s\n", to_json(o, m).dump(2).c_str());
    else
      print_table(o, m);
    return 0;
  });
}
