// ALINEA applied through the world's signal command and read from induction loops.
#include "control/meter.hpp"

#include <stdexcept>

#include "sim/common/error.hpp"
#include "sim/junctions/signals.hpp"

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

MeterSite meter_site(const Map& map, double dt, const std::string& detector_edge, double detector_pos_m) {
  const MeterSpec& m = map.scenario.meter;
  if (m.traffic_light < 0)
    throw InputError(map.scenario.source_file + ": map '" + map.scenario.name +
                     "' has no meter (a \"meter\" with a traffic light and detectors), so ALINEA cannot run on it");
  MeterSite site;
  site.light = m.traffic_light;
  site.light_id = map.net.traffic_lights[m.traffic_light].id;
  site.links = static_cast<int>(map.net.traffic_lights[m.traffic_light].links.size());
  site.detector_pos_m = detector_pos_m < 0.0 ? m.detector_pos_m : detector_pos_m;
  const int edge = map.net.edge_index(check_meter_edge(map, detector_edge));
  for (int lane : map.net.edges[edge].lanes) {
    site.detector_lanes.push_back(map.net.lanes[lane].id);
    make_induction_loop(map.net, site.detector_lanes.back(), site.detector_pos_m, dt,
                        map.scenario.source_file + ": meter");  // checks the position
  }
  return site;
}

AlineaMeter::AlineaMeter(const Map& map, const AlineaParams& p, double dt, const std::string& detector_edge,
                         double detector_pos_m)
    : alinea_(make_alinea(p)) {
  const MeterSite site = meter_site(map, dt, detector_edge, detector_pos_m);
  light_ = site.light;
  links_ = site.links;
  green_ = meter_state(MeterLight::Green, links_);
  yellow_ = meter_state(MeterLight::Yellow, links_);
  red_ = meter_state(MeterLight::Red, links_);
  for (const std::string& lane : site.detector_lanes)
    loops_.push_back(make_induction_loop(map.net, lane, site.detector_pos_m, dt, "meter"));
}

void AlineaMeter::before_step(World& w) {
  const MeterLight l = alinea_.light(w.time_s);
  set_signal_state(w, light_, l == MeterLight::Green ? green_ : l == MeterLight::Yellow ? yellow_ : red_);
}

void AlineaMeter::after_step(const World& w) {
  double occ = 0.0;
  for (const InductionLoop& loop : loops_) occ += read_induction_loop(w, loop).occupancy_pct;
  alinea_.observe(occ / static_cast<double>(loops_.size()), w.cfg.step_length_s);
}

}  // namespace fastsim::control
