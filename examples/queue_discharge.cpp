// queue-discharge: how fast a standing queue empties on the lane drop, in fastsim, with the same scene
// written as a SUMO .rou.xml for comparison (sumo -n maps/lane_drop/lane_drop.net.xml -r FILE
// --tripinfo-output trips.xml). Scenes: "single" (20 vehicles 7.5 m apart on the 1-lane edge 5) and
// "zipper" (two queues of 20 side by side on the 2-lane edge 4, 8 m apart, merging into edge 5).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <memory>

#include "examples/cli_common.hpp"
#include "sim/io/fcd_writer.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "sim/step/step.hpp"

using namespace fastsim;

int main(int argc, char** argv) {
  CLI::App app{"Discharge of a standing queue on lane_drop (IDM, speedFactor 1), and the same scene as SUMO routes.",
               "queue-discharge"};
  std::string scene = "zipper", rou_out, fcd_out, dir;
  app.add_option("--scene", scene, "single or zipper")
      ->check(CLI::IsMember({"single", "zipper"}))
      ->capture_default_str();
  app.add_option("--rou-out", rou_out, "Write the scene as a SUMO .rou.xml (all vehicles depart at 0)");
  app.add_option("--fcd-out", fcd_out, "Write fastsim's trajectories as SUMO FCD XML");
  app.add_option("--maps-dir", dir, "Directory holding the maps");
  return run_cli(app, argc, argv, [&]() {
    const Map map = load_map("lane_drop", maps_dir(dir));
    const RouteTable routes = build_route_table(map.net, map.scenario);
    SimConfig cfg;
    cfg.car_follow = CarFollowModel::Idm;  // deterministic: the scene is compared trajectory for trajectory
    World w(map.net, map.scenario, routes, cfg);
    struct Placed {
      std::string lane;
      double pos;
    };
    std::vector<Placed> placed;
    if (scene == "single")
      for (int k = 0; k < 20; ++k) placed.push_back({"5_0", 150.0 - 7.5 * k});
    else
      for (int k = 0; k < 20; ++k) {
        placed.push_back({"4_0", 275.0 - 8.0 * k});
        placed.push_back({"4_1", 275.0 - 8.0 * k});
      }
    for (const Placed& p : placed)
      w.spawn_vehicle(0, VehicleKind::Human, map.net.lane_by_id.at(p.lane), p.pos, 0.0, 1.0);
    std::unique_ptr<FcdWriter> fcd;
    if (!fcd_out.empty()) fcd = std::make_unique<FcdWriter>(fcd_out);
    while (w.time_s < 200.0 - 1e-9) {
      const double t = w.time_s;
      step(w);
      if (fcd) fcd->write_step(w, t);
    }
    if (fcd) fcd->finish();
    std::vector<double> exits = w.trips.exit_s;
    std::sort(exits.begin(), exits.end());
    std::printf("exit times (s):");
    for (double e : exits) std::printf(" %.0f", e);
    // Past the first few (still accelerating) and before the last few (no one behind them).
    const size_t first = 6, last = exits.size() - 6;
    std::printf("\nfastsim discharge over exits %zu..%zu: %.0f veh/h\n", first, last,
                3600.0 * (last - first) / (exits[last] - exits[first]));
    if (!rou_out.empty()) {
      AtomicFile file(rou_out);  // checked at commit, and never half-written
      std::ostream& out = file.stream();
      out << "<routes>\n  <vType id=\"car\" vClass=\"passenger\" carFollowModel=\"IDM\" speedDev=\"0\"/>\n"
          << "  <route id=\"r\" edges=\"" << (scene == "single" ? "5" : "4 5") << "\"/>\n";
      std::sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) { return a.pos < b.pos; });
      for (size_t k = 0; k < placed.size(); ++k)
        out << "  <vehicle id=\"v" << k << "\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"" << placed[k].pos
            << "\" departSpeed=\"0\" departLane=\"" << placed[k].lane.back() << "\"/>\n";
      out << "</routes>\n";
      file.commit();
    }
    return 0;
  });
}
