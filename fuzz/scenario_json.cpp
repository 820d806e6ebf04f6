// libFuzzer harness: scenario.json against the lane drop's network (read once), then the route table
// built from it, as load_map does. Any input must load or give an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/common/error.hpp"
#include "sim/net/net_reader.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fastsim::Network net = fastsim::read_net_xml(fastsim::maps_dir() + "/lane_drop/lane_drop.net.xml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fastsim::Scenario sc = fastsim::parse_scenario(text, "fuzz/scenario.json", net);
    const fastsim::RouteTable routes = fastsim::build_route_table(net, sc);
    (void)routes;
  } catch (const fastsim::InputError&) {
  }
  return 0;
}
