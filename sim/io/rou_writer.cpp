// .rou.xml writing.
#include "sim/io/rou_writer.hpp"

#include <cstdio>

#include "sim/common/atomic_file.hpp"

namespace fastsim {

void write_rou_xml(const std::string& path, const Scenario& sc, const Network& net,
                   const std::array<VehicleType, kNumVehicleKinds>& types, const std::vector<TripSpec>& trips) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  char buf[512];
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- fastsim episode of map " << sc.name << " -->\n";
  if (!sc.own_lane_changes)
    out << "<!-- the map's drivers make no lane changes of their own: give every vehicle laneChangeMode 0 at its "
           "departure (TraCI; validate-against-sumo does) -->\n";
  out << "<routes>\n";
  for (const VehicleType& t : types) {
    std::snprintf(
        buf, sizeof buf,
        "    <vType id=\"%s\" vClass=\"passenger\" carFollowModel=\"%s\" sigma=\"%g\" length=\"%g\" minGap=\"%g\" "
        "accel=\"%g\" decel=\"%g\" emergencyDecel=\"%g\" tau=\"%g\" lcStrategic=\"%g\" "
        "lcCooperative=\"%g\" lcSpeedGain=\"%g\" lcKeepRight=\"%g\" lcAssertive=\"%g\"/>\n",
        t.id.c_str(), t.car_follow == CarFollowModel::Krauss ? "Krauss" : "IDM", t.sigma, t.length_m, t.min_gap_m,
        t.accel_mps2, t.decel_mps2, t.emergency_decel_mps2, t.tau_s, t.lc_strategic, t.lc_cooperative, t.lc_speed_gain,
        t.lc_keep_right, t.lc_assertive);
    out << buf;
  }
  for (const Route& r : sc.routes) {
    out << "    <route id=\"" << r.id << "\" edges=\"";
    for (size_t k = 0; k < r.edges.size(); ++k) out << (k ? " " : "") << net.edges[r.edges[k]].id;
    out << "\"/>\n";
  }
  for (size_t k = 0; k < trips.size(); ++k) {
    const TripSpec& t = trips[k];
    std::snprintf(buf, sizeof buf,
                  "    <vehicle id=\"%zu\" type=\"%s\" route=\"%s\" depart=\"%.2f\" departLane=\"best\" "
                  "departSpeed=\"max\" speedFactor=\"%.6f\"/>\n",
                  k, types[static_cast<int>(t.kind)].id.c_str(), sc.routes[t.route].id.c_str(), t.scheduled_s,
                  t.speed_factor);
    out << buf;
  }
  out << "</routes>\n";
  file.commit();
}

}  // namespace fastsim
