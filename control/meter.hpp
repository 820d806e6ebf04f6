// ALINEA on a fastsim world: the map's meter light (Scenario::meter) shows what the controller asks for,
// and the controller reads the map's meter detectors (induction loops, one per lane) after each step.
#pragma once
#include <string>
#include <vector>

#include "control/alinea.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/metrics/induction_loop.hpp"
#include "sim/net/scenario.hpp"
#include "sim/step/world.hpp"

namespace fastsim::control {

// The state string that shows `light` on every link of a traffic light with `links` links.
std::string meter_state(MeterLight light, int links);

// The id of the meter's detector edge: `edge` (checked) or, when empty, the map's.
std::string check_meter_edge(const Map& map, const std::string& edge);

// Where a meter acts, by SUMO ids (so that SUMO can be metered by the same law): the light, how many
// links it controls, and the detector lanes and position. Throws InputError like AlineaMeter.
struct MeterSite {
  int light = -1;
  std::string light_id;
  int links = 0;
  std::vector<std::string> detector_lanes;
  double detector_pos_m = 0.0;
};
MeterSite meter_site(const Map& map, double step_length_s, const std::string& detector_edge = "",
                     double detector_pos_m = -1.0);

class AlineaMeter : public StepHooks {
 public:
  // Throws InputError when the map has no meter, the detectors (`detector_edge` empty / `detector_pos_m`
  // < 0: the map's) are off the network, or the parameters are bad.
  AlineaMeter(const Map& map, const AlineaParams& p, double step_length_s, const std::string& detector_edge = "",
              double detector_pos_m = -1.0);
  void reset() override { alinea_.reset(); }
  void before_step(World& w) override;       // the light for the step about to run
  void after_step(const World& w) override;  // the detectors' occupancy of the step just run
  const Alinea& alinea() const { return alinea_; }

 private:
  Alinea alinea_;
  int light_ = -1, links_ = 0;
  std::string green_, yellow_, red_;  // the light's three state strings, built once (no allocation per step)
  std::vector<InductionLoop> loops_;
};

}  // namespace fastsim::control
