// Scenario file reading (nlohmann::json) and map loading.
#include "sim/net/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>

#include "sim/common/error.hpp"
#include "sim/common/limits.hpp"
#include "sim/net/net_reader.hpp"
#include "sim/net/scenario_fields.hpp"

#ifndef FASTSIM_DEFAULT_MAPS_DIR
#define FASTSIM_DEFAULT_MAPS_DIR "maps"
#endif

namespace fastsim {
namespace {

using nlohmann::json;

// Every key a scenario file may hold, the RL part's (rl/rl_scenario.cpp) included: a misspelt key
// must not silently leave a default in place.
const std::set<std::string> kScenarioKeys = {"map",          "net_file",     "description",       "routes",
                                             "demand_vph",   "own_lane_changes", "normalisation_box", "activation_zones",
                                             "max_vehicles_C", "max_avs_N",  "meter",             "bottlenecks"};

void only_keys(const ScenarioFields& f, const json& obj, const std::set<std::string>& known, const std::string& ctx) {
  if (!obj.is_object()) f.fail(ctx + " must be an object");
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!known.count(it.key())) f.fail(ctx + ": unknown key '" + it.key() + "'");
}

bool edges_connected(const Network& net, int from, int to) {
  for (int lane : net.edges[from].lanes)
    if (net.link_towards(lane, to) >= 0) return true;
  return false;
}

}  // namespace

int Scenario::entry_of_route(int route) const {
  const auto it = std::find(entry_edges.begin(), entry_edges.end(), routes[route].edges.front());
  return static_cast<int>(it - entry_edges.begin());
}

// The checks of read_scenario on parsed JSON.
Scenario scenario_from_json(const json& j, const std::string& path, const Network& net);

json parse_scenario_json(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number beyond double
    throw InputError(source + ": malformed JSON: " + e.what());
  }
}

json read_scenario_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open scenario file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_scenario_json(text, path);
}

Scenario read_scenario(const std::string& path, const Network& net) {
  return scenario_from_json(read_scenario_json(path), path, net);
}

Scenario parse_scenario(const std::string& text, const std::string& source, const Network& net) {
  return scenario_from_json(parse_scenario_json(text, source), source, net);
}

Scenario scenario_from_json(const json& j, const std::string& path, const Network& net) {
  ScenarioFields f{path};
  Scenario sc;
  sc.source_file = path;
  only_keys(f, j, kScenarioKeys, "scenario");
  sc.name = f.str(j, "map", "scenario");
  const json& routes = f.need(j, "routes", "scenario");
  if (!routes.is_array() || routes.empty()) f.fail("'routes' must be a non-empty array");
  double share_sum = 0.0;
  for (size_t i = 0; i < routes.size(); ++i) {
    const std::string ctx = "route " + std::to_string(i);
    Route r;
    only_keys(f, routes[i], {"id", "group", "share", "edges"}, ctx);
    r.id = f.str(routes[i], "id", ctx);
    for (const Route& other : sc.routes)
      if (other.id == r.id) f.fail(ctx + ": duplicate route id '" + r.id + "'");
    r.group = f.str(routes[i], "group", ctx);
    r.share = f.num(routes[i], "share", ctx);
    if (r.share <= 0.0) f.fail(ctx + " ('" + r.id + "'): share must be positive");
    const json& edges = f.need(routes[i], "edges", ctx);
    if (!edges.is_array() || edges.empty()) f.fail(ctx + " ('" + r.id + "'): 'edges' must be a non-empty array");
    for (const json& e : edges) {
      if (!e.is_string()) f.fail(ctx + " ('" + r.id + "'): edge ids must be strings");
      r.edges.push_back(f.edge(net, e.get<std::string>(), ctx));
    }
    // A simple path: an edge twice means a loop, which a vehicle would drive round forever.
    for (size_t k = 0; k < r.edges.size(); ++k)
      for (size_t l = 0; l < k; ++l)
        if (r.edges[k] == r.edges[l])
          f.fail("route '" + r.id + "': edge '" + net.edges[r.edges[k]].id + "' appears twice; a route must be a simple path");
    for (size_t k = 0; k + 1 < r.edges.size(); ++k)
      if (!edges_connected(net, r.edges[k], r.edges[k + 1]))
        f.fail("route '" + r.id + "': edge '" + net.edges[r.edges[k]].id + "' does not lead to '" +
               net.edges[r.edges[k + 1]].id + "'");
    share_sum += r.share;
    if (std::find(sc.entry_edges.begin(), sc.entry_edges.end(), r.edges.front()) == sc.entry_edges.end())
      sc.entry_edges.push_back(r.edges.front());
    sc.routes.push_back(std::move(r));
  }
  constexpr double kShareSumTol = 1e-6;  // shares are written with a few decimals
  if (std::fabs(share_sum - 1.0) > kShareSumTol) f.fail("route shares sum to " + std::to_string(share_sum) + ", not 1");

  const json& levels = f.need(j, "demand_vph", "scenario");
  if (!levels.is_array() || levels.empty()) f.fail("'demand_vph' must be a non-empty array of input rates");
  for (const json& d : levels) {
    if (!d.is_number() || !(d.get<double>() >= 1 && d.get<double>() <= kMaxDemandVph))
      f.fail("'demand_vph' entries must be input rates in [1, " + std::to_string(static_cast<int>(kMaxDemandVph)) +
             "] veh/h, got " + d.dump());
    sc.demand_levels_vph.push_back(d.get<double>());
  }
  if (j.contains("bottlenecks")) {
    const json& bns = j.at("bottlenecks");
    if (!bns.is_array()) f.fail("'bottlenecks' must be an array");
    for (size_t i = 0; i < bns.size(); ++i) {
      const std::string ctx = "bottleneck " + std::to_string(i);
      Bottleneck b;
      only_keys(f, bns[i], {"name", "detector_edge", "detector_pos_m", "queue_edges"}, ctx);
      b.name = f.str(bns[i], "name", ctx);
      b.detector_edge = f.edge(net, f.str(bns[i], "detector_edge", ctx), ctx);
      b.detector_pos_m = f.num(bns[i], "detector_pos_m", ctx);
      const double len = net.lanes[net.edges[b.detector_edge].lanes.front()].length_m;
      if (b.detector_pos_m < 0 || b.detector_pos_m > len)
        f.fail(ctx + ": detector_pos_m must lie on the detector edge (0.." + std::to_string(len) + " m)");
      const json& q = f.need(bns[i], "queue_edges", ctx);
      if (!q.is_array() || q.empty()) f.fail(ctx + ": 'queue_edges' must be a non-empty array of edge ids");
      for (const json& e : q) {
        if (!e.is_string()) f.fail(ctx + ": edge ids must be strings");
        b.queue_edges.push_back(f.edge(net, e.get<std::string>(), ctx));
      }
      sc.bottlenecks.push_back(std::move(b));
    }
  }
  if (j.contains("own_lane_changes")) {
    const json& v = j.at("own_lane_changes");
    if (!v.is_boolean()) f.fail("scenario: field 'own_lane_changes' must be true or false");
    sc.own_lane_changes = v.get<bool>();
  }
  if (j.contains("meter")) {
    const json& m = j.at("meter");
    only_keys(f, m, {"traffic_light", "detector_edge", "detector_pos_m"}, "meter");
    const std::string tl = f.str(m, "traffic_light", "meter");
    sc.meter.traffic_light = net.traffic_light_index(tl);
    if (sc.meter.traffic_light < 0) f.fail("meter: the network has no traffic light '" + tl + "'");
    sc.meter.detector_edge = f.edge(net, f.str(m, "detector_edge", "meter"), "meter");
    sc.meter.detector_pos_m = f.num(m, "detector_pos_m", "meter");
  }
  return sc;
}

std::string maps_dir(const std::string& override_dir) {
  if (!override_dir.empty()) return override_dir;
  if (const char* env = std::getenv("FASTSIM_MAPS_DIR"); env && *env) return env;
  return FASTSIM_DEFAULT_MAPS_DIR;
}

std::vector<std::string> available_maps(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_directory() && std::filesystem::exists(entry.path() / "scenario.json"))
      names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

Map load_map(const std::string& name, const std::string& dir) {
  const std::filesystem::path folder = std::filesystem::path(dir) / name;
  const std::filesystem::path scenario_file = folder / "scenario.json";
  if (!std::filesystem::exists(scenario_file)) {
    std::string known;
    for (const std::string& m : available_maps(dir)) known += (known.empty() ? "" : ", ") + m;
    throw InputError("unknown map '" + name + "' (no " + scenario_file.string() +
                     "); available: " + (known.empty() ? "none in " + dir : known));
  }
  const json j = read_scenario_json(scenario_file.string());
  if (!j.is_object() || !j.contains("net_file") || !j["net_file"].is_string())
    throw InputError(scenario_file.string() + ": missing string field 'net_file'");
  Map m;
  m.net_file = (folder / j["net_file"].get<std::string>()).string();
  m.net = read_net_xml(m.net_file);
  m.scenario = scenario_from_json(j, scenario_file.string(), m.net);
  return m;
}

}  // namespace fastsim
