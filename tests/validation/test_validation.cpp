// validation/ without SUMO: the bottleneck observer, detector intervals, tolerance verdicts, the case
// files' round trip, the breakdown table, and the fastsim side against the simulator's own episode runner
// and breakdown detector.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/traffic/episode.hpp"
#include "sim/traffic/episodes.hpp"
#include "sim/common/error.hpp"
#include "sim/metrics/metrics.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"
#include "validation/breakdown_table.hpp"
#include "validation/figures.hpp"
#include "validation/simulators.hpp"

using namespace fastsim;
using namespace fastsim::validation;

namespace {

Bottleneck bottleneck_on(int detector_edge, int queue_edge) { return {"b", detector_edge, 100.0, {queue_edge}}; }

}  // namespace

TEST_CASE("observer counts a vehicle once, at the first step past the detector", "[unit][validation]") {
  const std::vector<Bottleneck> bns{bottleneck_on(2, 1)};
  BottleneckObserver obs(bns, 3);
  auto step = [&](double t, std::vector<std::tuple<int, int, double, double>> vs) {
    obs.begin_step();
    for (auto [id, e, p, v] : vs) obs.vehicle(id, e, p, v);
    obs.end_step(t);
  };
  step(1, {{0, 2, 90.0, 20.0}, {1, 1, 10.0, 0.5}});    // 0 before the detector; 1 queued upstream
  step(2, {{0, 2, 110.0, 21.0}, {1, 1, 11.0, 3.0}});   // 0 crosses; nobody slow upstream
  step(3, {{0, 2, 130.0, 22.0}, {2, 2, 100.0, 9.0}});  // 0 again (not counted); 2 exactly at the detector
  const auto tr = obs.take();
  REQUIRE(tr.size() == 1);
  CHECK(tr[0].crossing_time_s == std::vector<double>{2.0, 3.0});
  CHECK(tr[0].crossing_speed_mps == std::vector<double>{21.0, 9.0});
  CHECK(tr[0].queued == std::vector<uint8_t>{1, 0, 0});
}

TEST_CASE("detector intervals: flow per hour, mean crossing speed, saturated only if queued throughout",
          "[unit][validation]") {
  Scenario sc;
  sc.bottlenecks = {bottleneck_on(0, 1)};
  CaseResult r;
  r.bottlenecks.resize(1);
  BottleneckTrace& tr = r.bottlenecks[0];
  tr.queued.assign(180, 1);
  tr.queued[150] = 0;             // the third interval has one free step
  for (int k = 0; k < 30; ++k) {  // 30 crossings in [0, 60): 1800 veh/h at 20 m/s
    tr.crossing_time_s.push_back(1.0 + 2 * k);
    tr.crossing_speed_mps.push_back(20.0);
  }
  tr.crossing_time_s.push_back(61.0);  // the step (60, 61] belongs to the second interval
  tr.crossing_speed_mps.push_back(10.0);
  const auto bins = detector_bins(sc, r, 1.0, 180.0);
  REQUIRE(bins.size() == 3);
  CHECK(bins[0].flow_vph == Approx(1800.0));
  CHECK(bins[0].mean_speed_mps == Approx(20.0));
  CHECK(bins[1].flow_vph == Approx(60.0));
  CHECK(bins[1].mean_speed_mps == Approx(10.0));
  CHECK(bins[0].saturated);
  CHECK(bins[1].saturated);
  CHECK_FALSE(bins[2].saturated);
  CHECK(bins[2].flow_vph == 0.0);
}

TEST_CASE("case result files round-trip, a damaged one names the file", "[unit][validation]") {
  CaseResult r;
  r.simulator = "sumo";
  r.version = "SUMO 1.15.0";
  r.inserted_s = {0.0, 3.0, -1.0};
  r.exit_s = {40.0, -1.0, -1.0};
  r.stats.collisions = 0;
  r.stats.vehicle_steps = 77;
  r.stats.speed_sum_mps = 1234.5;
  r.step_wall_s = 0.25;
  r.bottlenecks = {{{39.0}, {25.0}, {0, 1, 1}}};
  r.breakdown = {1, 856.0};
  const std::string path = test::scratch_path("case_result.json");
  write_case_result(path, r);
  const CaseResult back = read_case_result(path);
  CHECK(back.inserted_s == r.inserted_s);
  CHECK(back.exit_s == r.exit_s);
  CHECK(back.stats.vehicle_steps == 77);
  CHECK(back.bottlenecks[0].queued == r.bottlenecks[0].queued);
  CHECK(back.version == r.version);
  CHECK(back.breakdown.broke_down());
  CHECK(back.breakdown.bottleneck == 1);
  CHECK(back.breakdown.onset_s == 856.0);
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("{\"simulator\": \"sumo\"", f);
    std::fclose(f);
  }
  CHECK_THROWS_WITH(read_case_result(path), Catch::Contains(path) && Catch::Contains("malformed"));
  std::filesystem::remove(path);
}

TEST_CASE("case specs round-trip, and SUMO's seed travels apart from the episode set's", "[unit][validation]") {
  CaseSpec c;
  c.map = "three_way";
  c.demand_vph = 1500;
  c.episode = 4;
  c.seed = 8715736;
  c.sumo_seed = 2;
  c.breakdown.zone_m = 150.0;
  c.breakdown.speed_mps = 6.5;
  c.breakdown.min_duration_s = 45.0;
  const std::string path = test::scratch_path("case_spec.json");
  write_case_spec(path, c);
  const CaseSpec back = read_case_spec(path);
  CHECK(back.map == "three_way");
  CHECK(back.demand_vph == 1500);
  CHECK(back.episode == 4);
  CHECK(back.seed == 8715736u);
  CHECK(back.sumo_seed == 2u);
  CHECK(back.breakdown.zone_m == 150.0);
  CHECK(back.breakdown.speed_mps == 6.5);
  CHECK(back.breakdown.min_duration_s == 45.0);
  std::filesystem::remove(path);
}

TEST_CASE("case specs record the staggered meter's parameters, its rate as ALINEA's", "[unit][validation]") {
  CaseSpec c;
  c.map = "lane_drop";
  c.controller = "stagger";
  c.alinea.gain_vph = 0.0;
  c.alinea.initial_rate_vph = 2057.14;
  c.alinea.min_cycle_s = 5.0;
  c.stagger.offsets = {0.0, 0.5, 0.25, 0.75};
  c.stagger.pair_choice = true;
  c.stagger.queue_zone_m = 45.0;
  c.stagger.guard_speed_mps = 14.0;
  c.stagger.guard_release_mps = 17.0;
  c.stagger.guard_cycle_s = 9.5;
  const std::string path = test::scratch_path("stagger_case.json");
  write_case_spec(path, c);
  const CaseSpec back = read_case_spec(path);
  CHECK(back.controller == "stagger");
  CHECK(back.stagger.offsets == c.stagger.offsets);
  CHECK(back.stagger.pair_choice);
  CHECK(back.stagger.queue_zone_m == 45.0);
  CHECK(back.stagger.guard_speed_mps == 14.0);
  CHECK(back.stagger.guard_release_mps == 17.0);
  CHECK(back.stagger.guard_cycle_s == 9.5);
  const control::StaggerParams p = case_stagger_params(back);
  CHECK(p.rate.initial_rate_vph == 2057.14);
  CHECK(p.rate.min_cycle_s == 5.0);
  CHECK(p.rate.gain_vph == 0.0);
  std::filesystem::remove(path);
}

TEST_CASE("the fastsim side's staggered meter: the light it shows is the meter's, traced per step",
          "[scenario][validation]") {
  const auto& lm = test::loaded_map("lane_drop");
  CaseSpec c;
  c.map = "lane_drop";
  c.controller = "stagger";
  c.demand_vph = 2500;
  c.duration_s = 60;
  c.alinea.gain_vph = 0.0;
  c.alinea.initial_rate_vph = 1800.0;  // a fixed 8 s cycle
  c.rou_file = test::scratch_path("stagger_case.rou.xml");
  EpisodeSetConfig set;
  set.duration_s = c.duration_s;
  std::vector<TripSpec> trips;
  generate_episode(lm.map.scenario, set, eval_episode(set, c.demand_vph, 0), trips);
  run_fastsim_case(c, lm.map, lm.routes, trips);
  // Without the pair choice the light follows the fixed schedule: links 0, 2, 1, 3 every 2 s, each a 1 s
  // green and a 2 s yellow (control/stagger.hpp); the trace holds what the world's light showed.
  std::ifstream in(c.rou_file + ".fastsim.stagger.csv");
  std::string line;
  std::getline(in, line);
  CHECK(line == "time_s,state,guarding,cycle_s");
  std::vector<std::string> states;
  while (std::getline(in, line)) states.push_back(line);
  REQUIRE(states.size() == 60u);
  // Link 0 due at 0 s of the cycle, link 2 at 2, link 1 at 4, link 3 at 6; at t = 0 link 3 is in the
  // yellow of the green due at -2 s (the schedule is periodic).
  CHECK(states[0] == "0,Grry,0,8");
  CHECK(states[1] == "1,yrrr,0,8");
  CHECK(states[2] == "2,yrGr,0,8");
  CHECK(states[4] == "4,rGyr,0,8");
  CHECK(states[6] == "6,ryrG,0,8");
  CHECK(states[8] == "8,Grry,0,8");
  CHECK(states[59] == "59,rryr,0,8");  // 59 = 7 * 8 + 3: link 2 in its yellow
  for (const char* suffix : {".fastsim.stagger.csv", ".fastsim.alinea.csv"}) std::filesystem::remove(c.rou_file + suffix);
}

TEST_CASE("the fastsim side runs the episode exactly as fastsim-run does", "[scenario][validation]") {
  const auto& lm = test::loaded_map("lane_drop");
  const rl::RlMap& map = lm.map;
  const RouteTable& routes = lm.routes;
  CaseSpec c;
  c.map = "lane_drop";
  c.demand_vph = 2500;
  c.episode = 3;
  c.duration_s = 400;
  EpisodeSetConfig set;
  set.duration_s = c.duration_s;
  std::vector<TripSpec> trips;
  generate_episode(map.scenario, set, eval_episode(set, c.demand_vph, c.episode), trips);
  const CaseResult r = run_fastsim_case(c, map, routes, trips);
  World w(map.net, map.scenario, routes);
  run_trips(w, trips, c.duration_s, "", episode_rng_seed(c.seed, 3));
  CHECK(r.inserted_s == w.trips.inserted_s);
  CHECK(r.exit_s == w.trips.exit_s);
  CHECK(r.stats.collisions == 0);
  // Every vehicle that left passed the detector on e1 (100 m before the 300 m exit lane's end) first.
  long long left = 0;
  for (double e : r.exit_s) left += e >= 0;
  CHECK(static_cast<long long>(r.bottlenecks[0].crossing_time_s.size()) >= left);
  CHECK(r.bottlenecks[0].queued.size() == 400u);
}

TEST_CASE("the fastsim side's breakdown is the detector's, fed after every step",
          "[scenario][validation][breakdown]") {
  const auto& lm = test::loaded_map("lane_drop");
  CaseSpec c;
  c.map = "lane_drop";
  c.demand_vph = 3000;  // far above the merges' capacity: a breakdown within the episode
  c.episode = 1;
  c.duration_s = 400;
  EpisodeSetConfig set;
  set.duration_s = c.duration_s;
  std::vector<TripSpec> trips;
  generate_episode(lm.map.scenario, set, eval_episode(set, c.demand_vph, c.episode), trips);
  const CaseResult r = run_fastsim_case(c, lm.map, lm.routes, trips);
  World w(lm.map.net, lm.map.scenario, lm.routes);
  w.reset(trips, episode_rng_seed(c.seed, c.episode));
  BreakdownDetector d(lm.map.net, lm.map.scenario, c.breakdown);
  while (w.time_s < c.duration_s - 1e-9) {
    step(w);
    d.observe(w, c.step_length_s);
  }
  REQUIRE(d.first_bottleneck() >= 0);
  CHECK(r.breakdown.bottleneck == d.first_bottleneck());
  CHECK(r.breakdown.onset_s == d.first_onset_s());
}

TEST_CASE("breakdown table: shares, mean onsets and first bottlenecks of both simulators",
          "[unit][validation][breakdown]") {
  BreakdownCondition c{"lane_drop", "nc", 2000, {"node 4", "node 5"}, {}, {}, {}, {}};
  c.fastsim = {{1, 100.0}, {-1, -1.0}, {1, 300.0}, {0, 500.0}};
  c.sumo = {{1, 120.0}, {1, 180.0}, {-1, -1.0}, {-1, -1.0}};
  c.fastsim_outflow_vph = {1500, 1900, 1600, 1700};
  c.sumo_outflow_vph = {1500, 1550, 1800, 1900};
  const BreakdownShare f = breakdown_share(c.fastsim, 2, c.fastsim_outflow_vph);
  CHECK(f.free_outflow_vph == Approx(1900.0));  // the one episode that never broke down
  CHECK(breakdown_share(c.sumo, 2, c.sumo_outflow_vph).free_outflow_vph == Approx(1850.0));
  CHECK(breakdown_share(c.fastsim, 2).free_outflow_vph == -1.0);  // no outflows given
  CHECK_THROWS_AS(breakdown_share(c.fastsim, 2, {1500.0}), InvariantError);
  CHECK(f.episodes == 4);
  CHECK(f.broke_down == 3);
  CHECK(f.pct == Approx(75.0));
  CHECK(f.mean_onset_s == Approx(300.0));  // (100 + 300 + 500) / 3
  CHECK(f.first == std::vector<int>{1, 2});
  BreakdownCondition calm{"lane_drop", "stagger", 2000, {"node 4", "node 5"}, {{-1, -1.0}}, {{-1, -1.0}}, {2000}, {1990}};
  const BreakdownShare none = breakdown_share(calm.sumo, 2);
  CHECK(none.pct == 0.0);
  CHECK(none.mean_onset_s == -1.0);
  const std::vector<CaseBreakdown> third = {{2, 10.0}};  // a map of two bottlenecks has no third
  CHECK_THROWS_AS(breakdown_share(third, 2), InvariantError);
  const std::string dir = test::scratch_path("breakdown_table");
  std::filesystem::create_directories(dir);
  write_breakdown_table(dir, "validate-against-sumo --map lane_drop", BreakdownParams{}, {c, calm});
  auto lines = [](const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  };
  const std::vector<std::string> md = lines(dir + "/breakdown.md");
  const auto has = [&](const std::string& row) { return std::find(md.begin(), md.end(), row) != md.end(); };
  CHECK(has("| map | controller | veh/h | broke down fastsim | onset s fastsim | free out fastsim | broke down SUMO | "
            "onset s SUMO | free out SUMO | first (fastsim / SUMO) |"));
  CHECK(has("| lane_drop | NC | 2000 | 75 % (3/4) | 300 | 1900 | 50 % (2/4) | 150 | 1850 | node 4 1 / 0; node 5 2 / 2 |"));
  CHECK(has("| lane_drop | stagger | 2000 | 0 % (0/1) | -1 | 2000 | 0 % (0/1) | -1 | 1990 | - |"));
  const std::vector<std::string> csv = lines(dir + "/breakdown.csv");
  REQUIRE(csv.size() == 5u);
  CHECK(csv[0] == "map,controller,demand_vph,simulator,episodes,broke_down,breakdown_pct,mean_onset_s,free_outflow_vph");
  CHECK(csv[1] == "lane_drop,nc,2000,fastsim,4,3,75,300,1900");
  CHECK(csv[2] == "lane_drop,nc,2000,sumo,4,2,50,150,1850");
  std::filesystem::remove_all(dir);
}

TEST_CASE("figures: the same results agree with themselves, a throughput gap beyond 5 points fails",
          "[unit][validation]") {
  const auto& lm = test::loaded_map("lane_drop");
  const rl::RlMap& map = lm.map;
  const RouteTable& routes = lm.routes;
  Condition cond{"lane_drop", 3000, 600, 1.0, {}, {}, {}};
  EpisodeSetConfig set;
  set.duration_s = cond.duration_s;
  std::vector<TripSpec> trips;
  generate_episode(map.scenario, set, eval_episode(set, 3000, 0), trips);
  CaseSpec c;
  c.duration_s = cond.duration_s;
  const CaseResult r = run_fastsim_case(c, map, routes, trips);
  cond.trips = {trips};
  cond.fastsim = {r};
  cond.sumo = {r};
  for (const Figure& f : condition_figures(map, routes, cond)) {
    INFO(f.name);
    CHECK(f.verdict != Verdict::Fail);
    CHECK(f.fastsim == f.sumo);
  }
  // Drop a tenth of the exits on the "SUMO" side: throughput falls by more than 5 points.
  CaseResult worse = r;
  int dropped = 0;
  for (double& e : worse.exit_s)
    if (e >= 0 && dropped++ % 5 == 0) e = -1.0;
  cond.sumo = {worse};
  bool throughput_failed = false;
  for (const Figure& f : condition_figures(map, routes, cond))
    if (f.name == "throughput_pct") throughput_failed = f.verdict == Verdict::Fail;
  CHECK(throughput_failed);
}

TEST_CASE("figures: the sampling bound does not hide a systematic travel-time gap", "[unit][validation]") {
  // Three episodes of thousands of vehicles; the "SUMO" side's trips take 40 % less time: far beyond
  // the 15 % and beyond 2 standard errors, so every route's median fails, with the bound in the note.
  const auto& lm = test::loaded_map("lane_drop");
  Condition cond{"lane_drop", 2500, 600, 1.0, {}, {}, {}};
  EpisodeSetConfig set;
  set.duration_s = cond.duration_s;
  for (int e = 0; e < 3; ++e) {
    std::vector<TripSpec> trips;
    generate_episode(lm.map.scenario, set, eval_episode(set, 2500, e), trips);
    CaseSpec c;
    c.duration_s = cond.duration_s;
    CaseResult r = run_fastsim_case(c, lm.map, lm.routes, trips);
    CaseResult faster = r;
    for (size_t t = 0; t < trips.size(); ++t)
      if (faster.exit_s[t] >= 0) faster.exit_s[t] = trips[t].scheduled_s + 0.6 * (r.exit_s[t] - trips[t].scheduled_s);
    cond.trips.push_back(trips);
    cond.fastsim.push_back(r);
    cond.sumo.push_back(faster);
  }
  int medians = 0;
  for (const Figure& f : condition_figures(lm.map, lm.routes, cond)) {
    if (f.name.rfind("travel_time_median_s[", 0) != 0 || f.sumo <= 0) continue;
    INFO(f.name << ": " << f.fastsim << " vs " << f.sumo << ", " << f.tolerance << "; " << f.note);
    CHECK(f.verdict == Verdict::Fail);
    CHECK(f.note.find("standard errors") != std::string::npos);
    ++medians;
  }
  CHECK(medians > 0);
}
