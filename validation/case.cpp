// Case files (JSON between the parent and its SUMO child processes) and the bottleneck observer.
#include "validation/case.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"

namespace fastsim::validation {

using nlohmann::json;

namespace {

json read_json(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open " + what);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed " + what + ": " + e.what());
  }
}

void write_json(const std::string& path, const json& j) {
  AtomicFile f(path);
  f.stream() << j.dump() << '\n';
  f.commit();
}

}  // namespace

std::string tensor_trace_path(const CaseSpec& c, const std::string& simulator) {
  return c.rou_file + "." + simulator + ".tensors.json";
}

void write_alinea_trace(const CaseSpec& c, const std::string& simulator, const control::Alinea& alinea) {
  AtomicFile f(c.rou_file + "." + simulator + ".alinea.csv");
  f.stream() << "cycle_end_s,occupancy_pct,rate_vph,next_cycle_s\n";
  for (const control::AlineaCycle& k : alinea.cycles())
    f.stream() << k.end_s << ',' << k.occupancy_pct << ',' << k.rate_vph << ',' << k.next_cycle_s << '\n';
  f.commit();
}

void write_stagger_trace(const CaseSpec& c, const std::string& simulator, const std::vector<StaggerStep>& steps) {
  AtomicFile f(c.rou_file + "." + simulator + ".stagger.csv");
  f.stream() << "time_s,state,guarding,cycle_s\n";
  for (const StaggerStep& s : steps)
    f.stream() << s.time_s << ',' << s.state << ',' << (s.guarding ? 1 : 0) << ',' << s.cycle_s << '\n';
  f.commit();
}

control::StaggerParams case_stagger_params(const CaseSpec& c) {
  control::StaggerParams p = c.stagger;
  p.rate = c.alinea;
  return p;
}

void write_case_spec(const std::string& path, const CaseSpec& c) {
  write_json(path, {{"map", c.map},
                    {"maps_dir", c.maps_dir},
                    {"car_follow", c.car_follow},
                    {"demand_vph", c.demand_vph},
                    {"episode", c.episode},
                    {"duration_s", c.duration_s},
                    {"step_length_s", c.step_length_s},
                    {"seed", c.seed},
                    {"sumo_seed", c.sumo_seed},
                    {"arrivals", c.arrivals},
                    {"controller", c.controller},
                    {"checkpoint", c.checkpoint},
                    {"av_share", c.av_share},
                    {"conservative_avs", c.conservative_avs},
                    {"trace_decisions", c.trace_decisions},
                    {"sigma", c.sigma},
                    {"trajectories", c.trajectories},
                    {"alinea",
                     {{"gain_vph", c.alinea.gain_vph},
                      {"target_occupancy_pct", c.alinea.target_occupancy_pct},
                      {"green_s", c.alinea.green_s},
                      {"yellow_s", c.alinea.yellow_s},
                      {"released_per_green", c.alinea.released_per_green},
                      {"min_cycle_s", c.alinea.min_cycle_s},
                      {"max_cycle_s", c.alinea.max_cycle_s},
                      {"initial_rate_vph", c.alinea.initial_rate_vph},
                      {"detector_edge", c.alinea_detector_edge},
                      {"detector_pos_m", c.alinea_detector_pos_m}}},
                    // the staggered meter's own parameters; its cycle's rate law is "alinea"'s
                    {"stagger",
                     {{"offsets", c.stagger.offsets},
                      {"pair_choice", c.stagger.pair_choice},
                      {"spare_slots", c.stagger.spare_slots},
                      {"queue_zone_m", c.stagger.queue_zone_m},
                      {"guard_speed_mps", c.stagger.guard_speed_mps},
                      {"guard_release_mps", c.stagger.guard_release_mps},
                      {"guard_cycle_s", c.stagger.guard_cycle_s}}},
                    {"breakdown",
                     {{"zone_m", c.breakdown.zone_m},
                      {"speed_mps", c.breakdown.speed_mps},
                      {"min_duration_s", c.breakdown.min_duration_s}}},
                    {"rou_file", c.rou_file},
                    {"result_file", c.result_file}});
}

CaseSpec read_case_spec(const std::string& path) {
  const json j = read_json(path, "validation case");
  CaseSpec c;
  try {
    c.map = j.at("map");
    c.maps_dir = j.at("maps_dir");
    c.car_follow = j.at("car_follow");
    c.demand_vph = j.at("demand_vph");
    c.episode = j.at("episode");
    c.duration_s = j.at("duration_s");
    c.step_length_s = j.at("step_length_s");
    c.seed = j.at("seed");
    c.sumo_seed = j.at("sumo_seed");
    c.arrivals = j.at("arrivals");
    if (c.arrivals != "episode" && c.arrivals != "uniform") throw InputError(path + ": unknown arrivals '" + c.arrivals + "'");
    c.controller = j.at("controller");
    if (c.controller != "nc" && c.controller != "alinea" && c.controller != "stagger" && c.controller != "policy")
      throw InputError(path + ": unknown controller '" + c.controller + "'");
    c.checkpoint = j.at("checkpoint");
    c.av_share = j.at("av_share");
    c.conservative_avs = j.at("conservative_avs");
    c.trace_decisions = j.at("trace_decisions");
    c.sigma = j.at("sigma");
    c.trajectories = j.at("trajectories");
    const json& a = j.at("alinea");
    c.alinea.gain_vph = a.at("gain_vph");
    c.alinea.target_occupancy_pct = a.at("target_occupancy_pct");
    c.alinea.green_s = a.at("green_s");
    c.alinea.yellow_s = a.at("yellow_s");
    c.alinea.released_per_green = a.at("released_per_green");
    c.alinea.min_cycle_s = a.at("min_cycle_s");
    c.alinea.max_cycle_s = a.at("max_cycle_s");
    c.alinea.initial_rate_vph = a.at("initial_rate_vph");
    c.alinea_detector_edge = a.at("detector_edge");
    c.alinea_detector_pos_m = a.at("detector_pos_m");
    const json& st = j.at("stagger");
    c.stagger.offsets = st.at("offsets").get<std::vector<double>>();
    c.stagger.pair_choice = st.at("pair_choice");
    c.stagger.spare_slots = st.at("spare_slots");
    c.stagger.queue_zone_m = st.at("queue_zone_m");
    c.stagger.guard_speed_mps = st.at("guard_speed_mps");
    c.stagger.guard_release_mps = st.at("guard_release_mps");
    c.stagger.guard_cycle_s = st.at("guard_cycle_s");
    c.stagger.rate = c.alinea;
    const json& bd = j.at("breakdown");
    c.breakdown.zone_m = bd.at("zone_m");
    c.breakdown.speed_mps = bd.at("speed_mps");
    c.breakdown.min_duration_s = bd.at("min_duration_s");
    c.rou_file = j.at("rou_file");
    c.result_file = j.at("result_file");
  } catch (const json::exception& e) {
    throw InputError(path + ": bad validation case: " + e.what());
  }
  return c;
}

void write_case_result(const std::string& path, const CaseResult& r) {
  json bns = json::array();
  for (const BottleneckTrace& b : r.bottlenecks)
    bns.push_back(
        {{"crossing_time_s", b.crossing_time_s}, {"crossing_speed_mps", b.crossing_speed_mps}, {"queued", b.queued}});
  write_json(path, {{"simulator", r.simulator},
                    {"version", r.version},
                    {"inserted_s", r.inserted_s},
                    {"exit_s", r.exit_s},
                    {"collisions", r.stats.collisions},
                    {"vehicle_steps", r.stats.vehicle_steps},
                    {"speed_sum_mps", r.stats.speed_sum_mps},
                    {"step_wall_s", r.step_wall_s},
                    {"action_counts", r.action_counts},
                    {"bottlenecks", bns},
                    {"breakdown",
                     {{"broke_down", r.breakdown.broke_down()},
                      {"onset_s", r.breakdown.onset_s},
                      {"bottleneck", r.breakdown.bottleneck}}}});
}

CaseResult read_case_result(const std::string& path) {
  const json j = read_json(path, "validation result");
  CaseResult r;
  try {
    r.simulator = j.at("simulator");
    r.version = j.at("version");
    r.inserted_s = j.at("inserted_s").get<std::vector<double>>();
    r.exit_s = j.at("exit_s").get<std::vector<double>>();
    r.stats.collisions = j.at("collisions");
    r.stats.vehicle_steps = j.at("vehicle_steps");
    r.stats.speed_sum_mps = j.at("speed_sum_mps");
    r.step_wall_s = j.at("step_wall_s");
    r.action_counts = j.at("action_counts").get<std::array<long long, 6>>();
    for (const json& b : j.at("bottlenecks"))
      r.bottlenecks.push_back({b.at("crossing_time_s").get<std::vector<double>>(),
                               b.at("crossing_speed_mps").get<std::vector<double>>(),
                               b.at("queued").get<std::vector<uint8_t>>()});
    const json& bd = j.at("breakdown");
    r.breakdown.bottleneck = bd.at("bottleneck");
    r.breakdown.onset_s = bd.at("onset_s");
    if (bd.at("broke_down").get<bool>() != r.breakdown.broke_down())
      throw InputError(path + ": breakdown: broke_down disagrees with its bottleneck");
  } catch (const json::exception& e) {
    throw InputError(path + ": bad validation result: " + e.what());
  }
  if (r.inserted_s.size() != r.exit_s.size()) throw InputError(path + ": trip columns differ in length");
  return r;
}

BottleneckObserver::BottleneckObserver(const std::vector<Bottleneck>& bns, int max_vehicle_ids)
    : bns_(bns),
      traces_(bns.size()),
      counted_(bns.size(), std::vector<uint8_t>(max_vehicle_ids, 0)),
      queued_now_(bns.size(), 0),
      crossed_now_(bns.size()) {}

void BottleneckObserver::begin_step() {
  std::fill(queued_now_.begin(), queued_now_.end(), 0);
  for (auto& c : crossed_now_) c.clear();
}

void BottleneckObserver::vehicle(int id, int edge, double pos_m, double speed_mps) {
  for (size_t b = 0; b < bns_.size(); ++b) {
    const Bottleneck& bn = bns_[b];
    if (edge == bn.detector_edge && pos_m >= bn.detector_pos_m && id >= 0 &&
        id < static_cast<int>(counted_[b].size()) && !counted_[b][id]) {
      counted_[b][id] = 1;
      crossed_now_[b].push_back(speed_mps);
    }
    if (speed_mps < kQueueSpeedMps)
      for (int q : bn.queue_edges)
        if (q == edge) queued_now_[b] = 1;
  }
}

void BottleneckObserver::end_step(double time_s) {
  for (size_t b = 0; b < bns_.size(); ++b) {
    traces_[b].queued.push_back(queued_now_[b]);
    for (const double v : crossed_now_[b]) {
      traces_[b].crossing_time_s.push_back(time_s);
      traces_[b].crossing_speed_mps.push_back(v);
    }
  }
}

std::vector<BottleneckTrace> BottleneckObserver::take() { return std::move(traces_); }

}  // namespace fastsim::validation
