// The two parts of scenario.json: the simulator reads routes and rates, the RL side activation zones, C, N
// and the normalisation box, each with errors that name the file and the field.
#include <catch2/catch.hpp>
#include <string>

#include "rl/rl_scenario.hpp"
#include "sim/common/error.hpp"
#include "sim/net/scenario.hpp"
#include "sim/net/scenario_fields.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {

const char* kSimPart = R"({"map": "t", "routes": [{"id": "r", "group": "g", "edges": ["1", "2", "3", "4", "5"], "share": 1}],
                           "demand_vph": [1000])";

std::string with_rl(const std::string& rl_fields) { return std::string(kSimPart) + ", " + rl_fields + "}"; }

const std::string kRlPart = R"("normalisation_box": {"x_min": 0, "y_min": -8, "x_max": 985, "y_max": 8},
                               "activation_zones": [{"edge": "3"}, {"edge": "5", "from_m": 10, "to_m": 100}],
                               "max_vehicles_C": 40, "max_avs_N": 6)";

rl::RlScenario parse_rl(const std::string& text) {
  return rl::rl_scenario_from_json(parse_scenario_json(text, "t/scenario.json"), "t/scenario.json",
                                   test::loaded_map("lane_drop").map.net);
}

std::string rl_error(const std::string& text) {
  try {
    parse_rl(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the simulator reads its part of a scenario file without the RL fields", "[rl][scenario]") {
  const Scenario sc = parse_scenario(std::string(kSimPart) + "}", "t/scenario.json", test::loaded_map("lane_drop").map.net);
  CHECK(sc.routes.size() == 1);
  CHECK(sc.demand_levels_vph == std::vector<double>{1000});
}

TEST_CASE("the RL part of a scenario file: zones, C, N and the box", "[rl][scenario]") {
  const rl::RlScenario rs = parse_rl(with_rl(kRlPart));
  CHECK(rs.max_vehicles_C == 40);
  CHECK(rs.max_avs_N == 6);
  CHECK(rs.box_max_x == 985.0);
  REQUIRE(rs.activation_zones.size() == 2);
  const Network& net = test::loaded_map("lane_drop").map.net;
  CHECK(rs.activation_zones[0].edge == net.edge_index("3"));
  CHECK(rs.activation_zones[0].from_m == 0.0);  // a zone without bounds covers its edge
  CHECK(rs.activation_zones[0].to_m == Approx(net.lanes[net.edges[net.edge_index("3")].lanes.front()].length_m));
  CHECK(rs.activation_zones[1].from_m == 10.0);
  CHECK(rs.activation_zones[1].to_m == 100.0);

  // The committed map's RL part as load_rl_map reads it.
  const rl::RlMap& m = test::loaded_map("lane_drop").map;
  CHECK(m.rl.max_vehicles_C == 400);
  CHECK(m.rl.max_avs_N == 64);
  CHECK(m.rl.activation_zones.size() == 3);
}

TEST_CASE("errors in the RL part name the file and the field", "[rl][scenario]") {
  // The error of the RL part with one piece of its text replaced.
  const auto error_with = [](const std::string& from, const std::string& to) {
    std::string t = kRlPart;
    REQUIRE(t.find(from) != std::string::npos);
    return rl_error(with_rl(t.replace(t.find(from), from.size(), to)));
  };
  CHECK(rl_error(std::string(kSimPart) + "}") == "t/scenario.json: scenario: missing field 'normalisation_box'");
  CHECK(error_with("\"x_max\": 985", "\"x_max\": -1") == "t/scenario.json: normalisation_box is empty");
  CHECK(error_with("{\"edge\": \"3\"}", "{\"edge\": \"9\"}") ==
        "t/scenario.json: activation zone 0: unknown edge '9'");
  CHECK(error_with("\"from_m\": 10", "\"from_m\": 200") ==
        "t/scenario.json: activation zone 1: need 0 <= from_m < to_m");
  CHECK(error_with("\"max_avs_N\": 6", "\"max_avs_N\": 2.5") == "t/scenario.json: C and N must be positive integers");
  CHECK(error_with("\"max_vehicles_C\": 40", "\"max_vehicles_C\": \"40\"") ==
        "t/scenario.json: scenario: field 'max_vehicles_C' must be a number");
}
