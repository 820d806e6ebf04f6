// The staggered meter on a fastsim world: the map's meter light shows each link its own green
// (control/stagger.hpp) and the cycle is ALINEA's (control/alinea.hpp; gain 0: a fixed cycle), read
// from the same meter detectors as AlineaMeter.
#pragma once
#include <string>
#include <vector>

#include "control/alinea.hpp"
#include "control/stagger.hpp"
#include "sim/metrics/induction_loop.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/net/scenario.hpp"
#include "sim/step/world.hpp"

namespace fastsim::control {

struct StaggerParams {
  AlineaParams rate;            // the cycle: released_per_green * 3600 / rate
  std::vector<double> offsets;  // per link, fraction of the cycle; empty: default_stagger_offsets
};

class StaggerMeter : public StepHooks {
 public:
  // Throws InputError like AlineaMeter, or when the offsets do not match the light's links.
  StaggerMeter(const Map& map, const StaggerParams& p, double step_length_s, const std::string& detector_edge = "",
               double detector_pos_m = -1.0);
  void reset() override;
  void before_step(World& w) override;
  void after_step(const World& w) override;
  const Alinea& alinea() const { return alinea_; }
  const std::string& state() const { return state_; }  // the state string of the last step

 private:
  Alinea alinea_;
  Stagger stagger_;
  int light_ = -1;
  double step_cycle_s_ = 0.0;  // the cycle the running step was shown under
  std::string state_;
  std::vector<InductionLoop> loops_;
};

}  // namespace fastsim::control
