// ALINEA applied through the world's signal command and read from induction loops.
#include "control/meter.hpp"

#include <stdexcept>

#include "sim/error.hpp"
#include "sim/signals.hpp"

namespace fastsim::control {

std::string meter_state(MeterLight light, int links) {
  return std::string(static_cast<size_t>(links), light == MeterLight::Green ? 'G' : light == MeterLight::Yellow ? 'y' : 'r');
}

namespace {
Alinea make_alinea(const AlineaParams& p) {
  if (*alinea_params_problem(p)) throw InputError(std::string("ALINEA: ") + alinea_params_problem(p));
  return Alinea(p);
}
}  // namespace

std::string check_meter_edge(const Map& map, const std::string& edge) {
  if (edge.empty()) return map.scenario.meter.detector_edge >= 0 ? map.net.edges[map.scenario.meter.detector_edge].id : "";
  const int e = map.net.edge_index(edge);
  if (e < 0 || map.net.edges[e].internal)
    throw InputError("ALINEA: detector edge '" + edge + "' is not a normal edge of map '" + map.scenario.name + "'");
  return edge;
}

AlineaMeter::AlineaMeter(const Map& map, const AlineaParams& p, double dt, const std::string& detector_edge,
                         double detector_pos_m)
    : alinea_(make_alinea(p)) {
  const MeterSpec& m = map.scenario.meter;
  if (m.traffic_light < 0)
    throw InputError(map.scenario.source_file + ": map '" + map.scenario.name +
                     "' has no meter (a \"meter\" with a traffic light and detectors), so ALINEA cannot run on it");
  light_ = m.traffic_light;
  links_ = static_cast<int>(map.net.traffic_lights[light_].links.size());
  const double pos = detector_pos_m < 0.0 ? m.detector_pos_m : detector_pos_m;
  const int edge = map.net.edge_index(check_meter_edge(map, detector_edge));
  for (int lane : map.net.edges[edge].lanes)
    loops_.push_back(make_induction_loop(map.net, map.net.lanes[lane].id, pos, dt, map.scenario.source_file + ": meter"));
}

void AlineaMeter::before_step(World& w) { set_signal_state(w, light_, meter_state(alinea_.light(w.time_s), links_)); }

void AlineaMeter::after_step(const World& w) {
  double occ = 0.0;
  for (const InductionLoop& loop : loops_) occ += read_induction_loop(w, loop).occupancy_pct;
  alinea_.observe(occ / static_cast<double>(loops_.size()), w.cfg.step_length_s);
}

}  // namespace fastsim::control
