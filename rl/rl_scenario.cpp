// The RL fields of scenario.json.
#include "rl/rl_scenario.hpp"

#include <cmath>

#include "sim/net/scenario_fields.hpp"

namespace fastsim::rl {

using nlohmann::json;

RlScenario rl_scenario_from_json(const json& j, const std::string& source, const Network& net) {
  ScenarioFields f{source};
  RlScenario rs;
  const json& box = f.need(j, "normalisation_box", "scenario");
  rs.box_min_x = f.num(box, "x_min", "normalisation_box");
  rs.box_min_y = f.num(box, "y_min", "normalisation_box");
  rs.box_max_x = f.num(box, "x_max", "normalisation_box");
  rs.box_max_y = f.num(box, "y_max", "normalisation_box");
  if (rs.box_max_x <= rs.box_min_x || rs.box_max_y <= rs.box_min_y) f.fail("normalisation_box is empty");
  const json& zones = f.need(j, "activation_zones", "scenario");
  // Without a zone no AV is ever activated: a policy would train and be evaluated on nothing.
  if (!zones.is_array() || zones.empty()) f.fail("'activation_zones' must be a non-empty array");
  for (size_t i = 0; i < zones.size(); ++i) {
    const std::string ctx = "activation zone " + std::to_string(i);
    ActivationZone z;
    z.edge = f.edge(net, f.str(zones[i], "edge", ctx), ctx);
    const double len = net.lanes[net.edges[z.edge].lanes.front()].length_m;
    z.from_m = zones[i].contains("from_m") ? f.num(zones[i], "from_m", ctx) : 0.0;
    z.to_m = zones[i].contains("to_m") ? f.num(zones[i], "to_m", ctx) : len;
    if (z.from_m < 0 || z.to_m <= z.from_m) f.fail(ctx + ": need 0 <= from_m < to_m");
    rs.activation_zones.push_back(z);
  }
  const double c = f.num(j, "max_vehicles_C", "scenario"), n = f.num(j, "max_avs_N", "scenario");
  if (c < 1 || n < 1 || c != std::floor(c) || n != std::floor(n)) f.fail("C and N must be positive integers");
  // The tensors hold C x N masks per sample: beyond these no training or evaluation fits in memory.
  constexpr double kMaxC = 4096, kMaxN = 1024;
  if (c > kMaxC) f.fail("max_vehicles_C must be at most " + std::to_string(static_cast<int>(kMaxC)) + ", got " + std::to_string(c));
  if (n > kMaxN || n > c)
    f.fail("max_avs_N must be at most " + std::to_string(static_cast<int>(kMaxN)) + " and at most max_vehicles_C");
  rs.max_vehicles_C = static_cast<int>(c);
  rs.max_avs_N = static_cast<int>(n);
  return rs;
}

RlScenario read_rl_scenario(const std::string& path, const Network& net) {
  return rl_scenario_from_json(read_scenario_json(path), path, net);
}

RlMap load_rl_map(const std::string& name, const std::string& dir) {
  RlMap m;
  static_cast<Map&>(m) = load_map(name, dir);
  m.rl = read_rl_scenario(m.scenario.source_file, m.net);
  return m;
}

}  // namespace fastsim::rl
