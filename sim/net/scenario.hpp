// A map's scenario file (maps/<name>/scenario.json), the simulator's part of it: routes with their demand
// shares, the input rates of the experiments, the bottlenecks measured and the meter's site. The same
// file's RL part (activation zones, the sizes C and N, the normalisation box) is read by rl/rl_scenario.hpp.
#pragma once
#include <string>
#include <vector>

#include "sim/net/network.hpp"

namespace fastsim {

struct Route {
  std::string id;
  std::string group;       // metric group, e.g. "freeway" or "ramp"
  std::vector<int> edges;  // normal edges, first = entry, last = exit
  double share = 0.0;      // fraction of the total input flow
};

// A bottleneck whose discharge is measured (validation/): a counter across every lane of `detector_edge`
// at `detector_pos_m` downstream of it; the bottleneck counts as saturated while a queue (a vehicle slower
// than the queue speed) stands on one of `queue_edges` upstream of it.
struct Bottleneck {
  std::string name;
  int detector_edge = -1;
  double detector_pos_m = 0.0;
  std::vector<int> queue_edges;
};

// Where a metering controller (ALINEA, SPEC 8) acts: a traffic light of the net that it switches, and
// point detectors on every lane of `detector_edge` at `detector_pos_m` whose mean occupancy it holds at
// its target.
struct MeterSpec {
  int traffic_light = -1;  // -1: the map has no meter
  int detector_edge = -1;
  double detector_pos_m = 0.0;
};

struct Scenario {
  std::string name;
  std::string source_file;
  std::vector<Route> routes;
  std::vector<int> entry_edges;           // distinct first edges of the routes
  std::vector<double> demand_levels_vph;  // the input rates of §3
  std::vector<Bottleneck> bottlenecks;  // optional; validation needs at least one
  MeterSpec meter;                      // optional ("meter" in scenario.json)
  // false: drivers make no lane changes of their own (SUMO laneChangeMode 0, as Flow's bottleneck
  // benchmarks set for every vehicle); only the lane actions of a controller's activated AVs change
  // lanes. Optional ("own_lane_changes" in scenario.json), default true (LC2013).
  bool own_lane_changes = true;

  int entry_of_route(int route) const;  // index into entry_edges
};

// Reads and checks a scenario against its network: every edge exists, consecutive route edges are
// connected, shares are positive and sum to 1.
Scenario read_scenario(const std::string& path, const Network& net);
// The same from the text of a scenario.json; `source` names it in errors.
Scenario parse_scenario(const std::string& text, const std::string& source, const Network& net);

// A map = its network and scenario, loaded from <maps_dir>/<name>/.
struct Map {
  std::string net_file;  // path of the .net.xml (SUMO runs the same file)
  Network net;
  Scenario scenario;
};

// The maps directory: `override_dir` if non-empty, else $FASTSIM_MAPS_DIR, else the source tree's maps/.
std::string maps_dir(const std::string& override_dir = "");
std::vector<std::string> available_maps(const std::string& dir);
Map load_map(const std::string& name, const std::string& dir);

}  // namespace fastsim
