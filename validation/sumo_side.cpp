// The SUMO side of a case, through libsumo: the same .net.xml and the exported episode (.rou.xml: same
// vehicles, depart times, routes, vTypes, departLane="best" departSpeed="max"), teleports off, every
// overlap reported as a collision. The only file of the project that includes libsumo.
#include <libsumo/libsumo.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

#include "control/meter.hpp"

#include "sim/error.hpp"
#include "validation/simulators.hpp"

namespace fastsim::validation {

bool sumo_available() { return true; }

std::string sumo_version() { return "linked with libsumo"; }

namespace {

int trip_id(const std::string& vehicle_id, int num_trips) {
  // The exported routes name vehicle k "k"; anything else is not ours.
  try {
    size_t used = 0;
    const int k = std::stoi(vehicle_id, &used);
    if (used == vehicle_id.size() && k >= 0 && k < num_trips) return k;
  } catch (const std::exception&) {
  }
  throw InvariantError("SUMO reports a vehicle '" + vehicle_id + "' that is not a trip of the episode");
}

// ALINEA's detectors as SUMO induction loops (E1), in an additional file beside the routes.
std::vector<std::string> write_meter_detectors(const control::MeterSite& site, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write the ALINEA detector file");
  out << "<additional>\n";
  std::vector<std::string> ids;
  for (const std::string& lane : site.detector_lanes) {
    ids.push_back("alinea_" + lane);
    out << "  <inductionLoop id=\"" << ids.back() << "\" lane=\"" << lane << "\" pos=\"" << site.detector_pos_m
        << "\" period=\"3600\" file=\"NUL\"/>\n";
  }
  out << "</additional>\n";
  if (!out) throw InputError(path + ": cannot write the ALINEA detector file");
  return ids;
}

}  // namespace

CaseResult run_sumo_case(const CaseSpec& c, const Map& map, int num_trips) {
  const std::string dt = std::to_string(c.step_length_s);
  // ALINEA: the same law and site as fastsim's meter, reading SUMO's loops and setting SUMO's light.
  std::unique_ptr<control::Alinea> alinea;
  control::MeterSite site;
  std::vector<std::string> loops;
  std::vector<std::string> extra;
  if (c.controller == "alinea") {
    if (*control::alinea_params_problem(c.alinea))
      throw InputError(std::string("ALINEA: ") + control::alinea_params_problem(c.alinea));
    alinea = std::make_unique<control::Alinea>(c.alinea);
    site = control::meter_site(map, c.step_length_s, c.alinea_detector_edge, c.alinea_detector_pos_m);
    const std::string det = c.rou_file + ".det.xml";
    loops = write_meter_detectors(site, det);
    extra = {"--additional-files", det};
  }
  try {
    std::vector<std::string> args = {"sumo", "-n", map.net_file, "-r", c.rou_file, "--begin", "0", "--end",
                                std::to_string(c.duration_s), "--step-length", dt, "--seed", std::to_string(c.seed),
                                // teleports are not modelled in fastsim, so SUMO's are switched off;
                                // a collision is an overlap, as in fastsim
                                "--time-to-teleport", "-1", "--collision.action", "warn", "--collision.mingap-factor",
                                "0", "--xml-validation", "never", "--no-step-log", "true", "--no-warnings", "true",
                                "--duration-log.disable", "true"};
    args.insert(args.end(), extra.begin(), extra.end());
    libsumo::Simulation::start(args);
  } catch (const std::exception& e) {
    throw InputError(c.rou_file + ": SUMO refused the case: " + e.what());
  }
  std::cout.unsetf(std::ios::fixed);  // SUMO switches std::cout to fixed, 2 decimals
  std::cout.precision(6);

  CaseResult r;
  r.simulator = "sumo";
  r.version = libsumo::Simulation::getVersion().second;
  r.inserted_s.assign(num_trips, -1.0);
  r.exit_s.assign(num_trips, -1.0);
  BottleneckObserver obs(map.scenario.bottlenecks, num_trips);
  const long long steps = static_cast<long long>(c.duration_s / c.step_length_s + 0.5);
  for (long long k = 0; k < steps; ++k) {
    if (alinea)
      libsumo::TrafficLight::setRedYellowGreenState(
          site.light_id, control::meter_state(alinea->light(libsumo::Simulation::getTime()), site.links));
    const auto t0 = std::chrono::steady_clock::now();
    libsumo::Simulation::step();
    r.step_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (alinea) {
      double occ = 0.0;
      for (const std::string& id : loops) occ += libsumo::InductionLoop::getLastStepOccupancy(id);
      alinea->observe(occ / static_cast<double>(loops.size()), c.step_length_s);
    }
    const double t = libsumo::Simulation::getTime();
    for (const std::string& id : libsumo::Simulation::getDepartedIDList())
      r.inserted_s[trip_id(id, num_trips)] = t - c.step_length_s;  // inserted at the start of the step
    for (const std::string& id : libsumo::Simulation::getArrivedIDList()) r.exit_s[trip_id(id, num_trips)] = t;
    r.stats.collisions += static_cast<long long>(libsumo::Simulation::getCollisions().size());
    obs.begin_step();
    for (const std::string& id : libsumo::Vehicle::getIDList()) {
      const double v = libsumo::Vehicle::getSpeed(id);
      r.stats.speed_sum_mps += v;
      ++r.stats.vehicle_steps;
      obs.vehicle(trip_id(id, num_trips), map.net.edge_index(libsumo::Vehicle::getRoadID(id)),
                  libsumo::Vehicle::getLanePosition(id), v);
    }
    obs.end_step(t);
  }
  libsumo::Simulation::close();
  r.bottlenecks = obs.take();
  return r;
}

}  // namespace fastsim::validation
