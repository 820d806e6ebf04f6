// libFuzzer harness: scenario.json against the lane drop's network (read once): the simulator's part, the
// route table built from it, as load_map does, and the RL part, as load_rl_map does. Any input must load
// or give an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rl/rl_scenario.hpp"
#include "sim/common/error.hpp"
#include "sim/net/net_reader.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "sim/net/scenario_fields.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fastsim::Network net = fastsim::read_net_xml(fastsim::maps_dir() + "/lane_drop/lane_drop.net.xml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fastsim::Scenario sc = fastsim::parse_scenario(text, "fuzz/scenario.json", net);
    const fastsim::RouteTable routes = fastsim::build_route_table(net, sc);
    (void)routes;
    const fastsim::rl::RlScenario rl =
        fastsim::rl::rl_scenario_from_json(fastsim::parse_scenario_json(text, "fuzz/scenario.json"), "fuzz/scenario.json", net);
    (void)rl;
  } catch (const fastsim::InputError&) {
  }
  return 0;
}
