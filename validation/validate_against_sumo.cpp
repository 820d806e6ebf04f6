// validate-against-sumo: the same maps and evaluation episodes in fastsim and in SUMO (libsumo, one child
// process per SUMO case), and a side-by-side agreement report with a tolerance and a verdict per figure.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "control/meter.hpp"
#include "control/stagger_meter.hpp"
#include "examples/alinea_options.hpp"
#include "examples/cli_common.hpp"
#include "rl/ppo/loaded_policy.hpp"
#include "sim/common/atomic_file.hpp"
#include "sim/io/rou_writer.hpp"
#include "sim/metrics/metrics.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "sim/traffic/episodes.hpp"
#include "validation/breakdown_table.hpp"
#include "validation/capacity.hpp"
#include "validation/child_processes.hpp"
#include "validation/gain_table.hpp"
#include "validation/report.hpp"
#include "validation/simulators.hpp"
#include "validation/validate_options.hpp"
#include "sim/common/rng_streams.hpp"

#ifndef FASTSIM_SOURCE_DIR
#define FASTSIM_SOURCE_DIR "."
#endif

using namespace fastsim;
using namespace fastsim::validation;
namespace fs = std::filesystem;

namespace {

std::vector<TripSpec> case_trips(const Scenario& sc, const CaseSpec& c) {
  if (c.arrivals == "uniform") {
    Rng rng(c.seed, rng_streams::kUniformArrivalsBase + static_cast<uint64_t>(c.episode));
    ConstantDemand d;
    d.demand_vph = c.demand_vph;
    d.duration_s = c.duration_s;
    d.av_share = 0.0;
    return uniform_demand(sc, d, rng);
  }
  EpisodeSetConfig set;
  set.seed = c.seed;
  set.duration_s = c.duration_s;
  set.av_share = c.av_share;
  set.conservative_avs = c.conservative_avs;
  std::vector<TripSpec> trips;
  generate_episode(sc, set, eval_episode(set, c.demand_vph, c.episode), trips);
  return trips;
}

int run_worker(const std::string& case_file) {
  const CaseSpec c = read_case_spec(case_file);
  const rl::RlMap map = rl::load_rl_map(c.map, c.maps_dir);
  const std::vector<TripSpec> trips = case_trips(map.scenario, c);
  const CaseResult r = run_sumo_case(c, map, trips);
  write_case_result(c.result_file, r);
  return 0;
}

std::string join_command(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(i == 0 ? "validate-against-sumo" : argv[i]);
  return s;
}

// Draws the plots from the CSVs; returns "" when drawn, else why not.
std::string draw_plots(const std::string& dir) {
  const std::string script = std::string(FASTSIM_SOURCE_DIR) + "/validation/plot_validation.py";
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string log = (fs::path(dir) / "plots.log").string();
  const std::string cmd = python + " '" + script + "' '" + dir + "' > '" + log + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) return "not drawn (" + cmd + " failed; see plots.log)";
  return "";
}

struct Job {
  int map;
  std::string base;  // cases/<map>_<demand>_ep<k>: .rou.xml, .case.json, .sumo.json, .sumo.log
  CaseSpec spec;
  std::vector<TripSpec> trips;
  CaseResult fastsim, sumo;
};

// Every case of every map and controller, its routes exported for SUMO and its case file written; a
// condition per (map, controller, rate) holding o.episodes consecutive jobs.
struct Plan {
  std::vector<rl::RlMap> maps;
  std::vector<RouteTable> tables;
  std::vector<Job> work;
  std::vector<Condition> conditions;
  std::vector<int> condition_map;
  std::vector<std::string> condition_controller;
};

Plan plan_cases(const Options& o, const Controlled& ctl_of, const std::vector<std::string>& names,
                const std::string& dir, const fs::path& cases) {
  Plan plan;
  std::vector<rl::RlMap>& maps = plan.maps;
  std::vector<RouteTable>& tables = plan.tables;
  std::vector<Job>& work = plan.work;
  std::vector<Condition>& conditions = plan.conditions;
  std::vector<int>& condition_map = plan.condition_map;
  std::vector<std::string>& condition_controller = plan.condition_controller;
  const std::vector<std::string>& controllers = ctl_of.controllers;
  const double av_share = ctl_of.av_share;
  const bool conservative_avs = ctl_of.conservative_avs;
  // Every case of every map, the routes exported for SUMO.
  for (const std::string& n : names) {
    maps.push_back(rl::load_rl_map(n, dir));
    tables.push_back(build_route_table(maps.back().net, maps.back().scenario));
    if (maps.back().scenario.bottlenecks.empty())
      throw InputError(maps.back().scenario.source_file + ": no 'bottlenecks' to measure (validation needs one)");
    if (o.controller == "alinea")  // the meter must exist on every map (one-line error otherwise)
      control::AlineaMeter(maps.back(), o.alinea.params, o.step_length_s, o.alinea.detector_edge,
                           o.alinea.detector_pos_m);
    if (o.controller == "stagger")
      control::StaggerMeter(maps.back(), o.stagger, o.step_length_s, o.alinea.detector_edge, o.alinea.detector_pos_m);
  }
  for (size_t m = 0; m < maps.size(); ++m) {
    const Scenario& sc = maps[m].scenario;
    const std::vector<double> demands = o.demands.empty() ? sc.demand_levels_vph : o.demands;
    for (const std::string& ctl : controllers)
      for (double d : demands) {
        conditions.push_back({ctl == "nc" ? sc.name : sc.name + " (" + controller_label(ctl) + ")",
                              d,
                              o.duration_s,
                              o.step_length_s,
                              {},
                              {},
                              {}});
        condition_map.push_back(static_cast<int>(m));
        condition_controller.push_back(ctl);
        for (int e = 0; e < o.episodes; ++e) {
          char name[160];
          std::snprintf(name, sizeof name, "%s_%s%g_%s%d", sc.name.c_str(), ctl == "nc" ? "" : (ctl + "_").c_str(), d,
                        o.capacity ? "u" : "ep", e);
          Job j{static_cast<int>(m), (cases / name).string(), {}, {}, {}, {}};
          j.spec.map = sc.name;
          j.spec.maps_dir = dir;
          j.spec.car_follow = o.car_follow;
          j.spec.demand_vph = d;
          j.spec.episode = e;
          j.spec.duration_s = o.duration_s;
          j.spec.step_length_s = o.step_length_s;
          j.spec.seed = o.seed;
          j.spec.sumo_seed = o.sumo_seed < 0 ? o.seed : static_cast<uint64_t>(o.sumo_seed);
          j.spec.arrivals = o.capacity ? "uniform" : "episode";
          j.spec.controller = ctl;
          j.spec.checkpoint = o.checkpoint;
          j.spec.av_share = av_share;
          j.spec.conservative_avs = conservative_avs;
          j.spec.trace_decisions = o.trace_decisions;
          j.spec.sigma = o.sigma;
          j.spec.trajectories = o.trajectories;
          j.spec.alinea = o.alinea.params;
          j.spec.alinea_detector_edge = o.alinea.detector_edge;
          j.spec.alinea_detector_pos_m = o.alinea.detector_pos_m;
          j.spec.stagger = o.stagger;
          j.spec.breakdown = o.breakdown;
          j.spec.rou_file = j.base + ".rou.xml";
          j.spec.result_file = j.base + ".sumo.json";
          j.trips = case_trips(sc, j.spec);
          SimConfig types_of;
          types_of.car_follow = parse_car_follow(o.car_follow);
          types_of.sigma = o.sigma;
          write_rou_xml(j.spec.rou_file, sc, maps[m].net, world_types(types_of), j.trips);
          write_case_spec(j.base + ".case.json", j.spec);
          work.push_back(std::move(j));
        }
      }
  }
  return plan;
}

// fastsim first, `jobs` cases at a time (the same load on the machine as the SUMO processes), then SUMO
// in child processes.
void run_cases(Plan& plan, int jobs) {
  std::vector<Job>& work = plan.work;
  const std::vector<rl::RlMap>& maps = plan.maps;
  const std::vector<RouteTable>& tables = plan.tables;
  std::vector<std::string> errors(work.size());
#pragma omp parallel for schedule(dynamic) num_threads(jobs)
  for (size_t k = 0; k < work.size(); ++k) {
    try {
      work[k].fastsim = run_fastsim_case(work[k].spec, maps[work[k].map], tables[work[k].map], work[k].trips);
    } catch (const std::exception& e) {
      errors[k] = e.what();
    }
  }
  for (const std::string& e : errors)
    if (!e.empty()) throw InputError(e);
  std::printf("  fastsim: %zu cases done; SUMO running ...\n", work.size());
  std::fflush(stdout);

  std::vector<ChildJob> children;
  const std::string self = self_executable();
  for (const Job& j : work) children.push_back({{self, "--sumo-case", j.base + ".case.json"}, j.base + ".sumo.log"});
  const std::vector<int> failed = run_children(children, jobs);
  if (!failed.empty())
    throw InputError(std::to_string(failed.size()) + " SUMO case(s) failed, first: see " +
                     children[failed.front()].log_file);
  for (Job& j : work) j.sumo = read_case_result(j.spec.result_file);
}

// Capacity mode: capacity.md / capacity.csv and the table on stdout.
int report_capacity(const Options& o, const Plan& plan, const fs::path& out, const std::string& command) {
  const std::vector<rl::RlMap>& maps = plan.maps;
  const std::vector<Job>& work = plan.work;
  std::vector<Scenario> scenarios;
  for (const Map& m : maps) scenarios.push_back(m.scenario);
  std::vector<CapacityRun> runs;
  for (const Job& j : work) runs.push_back({j.map, j.spec.demand_vph, &j.fastsim, &j.sumo});
  const std::vector<CapacityFigures> figs =
      write_capacity_report(out.string(), command, scenarios, runs, o.step_length_s, o.duration_s, o.car_follow);
  std::printf("  %-10s %-28s %22s %22s %16s\n", "map", "bottleneck", "free-flow fast/SUMO", "discharge fast/SUMO",
              "drop % fast/SUMO");
  for (const CapacityFigures& f : figs)
    std::printf("  %-10s %-28s %10.0f / %-9.0f %10.0f / %-9.0f %7.1f / %-6.1f\n", f.map.c_str(), f.bottleneck.c_str(),
                f.free_flow_vph[0], f.free_flow_vph[1], f.discharge_vph[0], f.discharge_vph[1], f.drop_pct(0),
                f.drop_pct(1));
  std::printf("  report: %s/capacity.md\n", out.c_str());
  return 0;
}

// The agreement report (report.md, CSVs, plots), the controller's gain table, the breakdown table, and the
// headline on stdout.
// Returns 3 when a figure fails.
int report_agreement(const Options& o, Plan& plan, const fs::path& out, const std::string& command, int jobs) {
  const std::vector<rl::RlMap>& maps = plan.maps;
  const std::vector<RouteTable>& tables = plan.tables;
  std::vector<Job>& work = plan.work;
  std::vector<Condition>& conditions = plan.conditions;
  const std::vector<int>& condition_map = plan.condition_map;
  const std::vector<std::string>& condition_controller = plan.condition_controller;
  // Figures per condition, speed per map.
  std::vector<ConditionReport> reports;
  std::vector<BreakdownCondition> breakdowns;
  std::string sumo_ver;
  size_t k = 0;
  for (size_t c = 0; c < conditions.size(); ++c) {
    Condition& cond = conditions[c];
    const rl::RlMap& map = maps[condition_map[c]];
    ConditionReport rep{cond.map, cond.demand_vph, {}, {}, {}};
    BreakdownCondition brk{map.scenario.name, condition_controller[c], cond.demand_vph, {}, {}, {}, {}, {}};
    for (const Bottleneck& b : map.scenario.bottlenecks) brk.bottlenecks.push_back(b.name);
    // A case's outflow (exits per hour after the warm-up) as the simulator's metrics compute it.
    const auto outflow_vph = [&](const CaseResult& r, const std::vector<TripSpec>& trips) {
      MetricsAccumulator acc;
      acc.add(map.net, map.scenario, tables[condition_map[c]], TripRecords{trips, r.inserted_s, r.exit_s}, r.stats,
              o.duration_s);
      return acc.result().outflow_vph;
    };
    for (int e = 0; e < o.episodes; ++e, ++k) {
      cond.trips.push_back(work[k].trips);
      cond.fastsim.push_back(work[k].fastsim);
      cond.sumo.push_back(work[k].sumo);
      for (int a = 0; a < 6; ++a) {
        rep.fastsim_actions[a] += work[k].fastsim.action_counts[a];
        rep.sumo_actions[a] += work[k].sumo.action_counts[a];
      }
      brk.fastsim.push_back(work[k].fastsim.breakdown);
      brk.sumo.push_back(work[k].sumo.breakdown);
      brk.fastsim_outflow_vph.push_back(outflow_vph(work[k].fastsim, work[k].trips));
      brk.sumo_outflow_vph.push_back(outflow_vph(work[k].sumo, work[k].trips));
      sumo_ver = work[k].sumo.version;
      for (const DetectorBin& b : detector_bins(map.scenario, work[k].fastsim, o.step_length_s, o.duration_s))
        rep.fastsim_bins.push_back(b);
      for (const DetectorBin& b : detector_bins(map.scenario, work[k].sumo, o.step_length_s, o.duration_s))
        rep.sumo_bins.push_back(b);
    }
    rep.figures = condition_figures(map, tables[condition_map[c]], cond);
    reports.push_back(std::move(rep));
    breakdowns.push_back(std::move(brk));
  }
  std::vector<SpeedRow> speed;
  for (size_t m = 0; m < maps.size(); ++m) {
    std::vector<const CaseResult*> f, s;
    for (const Job& j : work)
      if (j.map == static_cast<int>(m)) {
        f.push_back(&j.fastsim);
        s.push_back(&j.sumo);
      }
    speed.push_back({maps[m].scenario.name, vehicle_steps_per_s(f), vehicle_steps_per_s(s)});
  }
  ReportMeta meta{command,      sumo_ver,   o.car_follow, o.step_length_s,
                  o.duration_s, o.episodes, jobs,         o.no_plots ? "skipped (--no-plots)" : ""};
  write_report(out.string(), meta, reports, speed);
  if (!o.no_plots) {
    meta.plots = draw_plots(out.string());
    if (!meta.plots.empty()) write_report(out.string(), meta, reports, speed);
  }

  // The headline on stdout.
  std::printf("  %-10s %8s %14s %14s %16s %16s  %s\n", "map", "veh/h", "thr% fastsim", "thr% SUMO", "discharge fast",
              "discharge SUMO", "verdicts (P/F/na)");
  for (const ConditionReport& r : reports) {
    const Tally t = tally({r});
    double tf = 0, ts = 0, df = 0, ds = 0;
    for (const Figure& g : r.figures) {
      if (g.name == "throughput_pct") tf = g.fastsim, ts = g.sumo;
      if (g.name.rfind("discharge_vph", 0) == 0 && df == 0) df = g.fastsim, ds = g.sumo;
    }
    std::printf("  %-10s %8.0f %14.1f %14.1f %16.0f %16.0f  %d/%d/%d\n", r.map.c_str(), r.demand_vph, tf, ts, df, ds,
                t.pass, t.fail, t.not_applicable);
  }
  for (const SpeedRow& s : speed)
    std::printf("  speed %-10s fastsim %.3g vs SUMO %.3g vehicle-steps/s: %.1fx\n", s.map.c_str(), s.fastsim_vps,
                s.sumo_vps, s.sumo_vps > 0 ? s.fastsim_vps / s.sumo_vps : 0.0);
  if (o.controller != "nc") write_gain_table(out.string(), command, reports, condition_controller, o.controller);
  write_breakdown_table(out.string(), command, o.breakdown, breakdowns);
  const Tally t = tally(reports);
  std::printf("  %d PASS, %d FAIL, %d n/a; report: %s/report.md%s\n", t.pass, t.fail, t.not_applicable, out.c_str(),
              meta.plots.empty() ? "" : (" (plots " + meta.plots + ")").c_str());
  return t.fail > 0 ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Run the same maps and evaluation episodes in fastsim and in SUMO (libsumo, one child process per SUMO\n"
      "case) and write a side-by-side agreement report to DIR: report.md (PASS/FAIL per figure with its\n"
      "tolerance), figures.csv, detector.csv, speed.csv, plots, and breakdown.md / breakdown.csv (each\n"
      "condition's breakdowns by the same detector in both). Exit status 0 when every figure passes, 3 when\n"
      "the report holds a FAIL, 1 on an error.",
      "validate-against-sumo"};
  Options o;
  add_options(app, o);
  return run_cli(app, argc, argv, [&]() -> int {
    if (!o.worker_case.empty()) return run_worker(o.worker_case);
    if (!sumo_available()) throw InputError("SUMO is " + sumo_version());
    const Controlled ctl = check_options(app, o);
    const int jobs = o.jobs > 0 ? o.jobs : omp_get_num_procs();
    const std::string dir = maps_dir(o.maps_dir);
    const std::vector<std::string> names = o.map == "all" ? available_maps(dir) : std::vector<std::string>{o.map};
    if (names.empty()) throw InputError("no maps in " + dir);
    const fs::path out = fs::absolute(o.out), cases = out / "cases";
    std::error_code ec;
    fs::create_directories(cases, ec);
    if (ec) throw InputError(cases.string() + ": cannot create the report directory: " + ec.message());

    Plan plan = plan_cases(o, ctl, names, dir, cases);
    std::printf("validate-against-sumo: %zu map(s), %zu case(s) per simulator, %d job(s); report in %s\n",
                plan.maps.size(), plan.work.size(), jobs, out.c_str());
    std::fflush(stdout);
    run_cases(plan, jobs);
    const std::string command = join_command(argc, argv);
    return o.capacity ? report_capacity(o, plan, out, command) : report_agreement(o, plan, out, command, jobs);
  });
}
