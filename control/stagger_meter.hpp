// The staggered meter on a fastsim world: the map's meter light shows each link its own green and the
// cycle is ALINEA's (gain 0: a fixed cycle) or the guard's, read from the same meter detectors as
// AlineaMeter. The decisions are StaggerController's (control/stagger.hpp); this file finds where they
// act (StaggerSite, by the network's ids, so that SUMO can be metered at the same site) and feeds the
// controller fastsim's readings.
#pragma once
#include <string>
#include <vector>

#include "control/meter.hpp"
#include "control/stagger.hpp"
#include "sim/metrics/induction_loop.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/net/scenario.hpp"
#include "sim/step/world.hpp"

namespace fastsim::control {

// Where a staggered meter acts and what it reads.
struct StaggerSite {
  MeterSite meter;               // the light, its links, ALINEA's detectors
  std::vector<int> partners;     // per link: the link whose lane merges with its lane at the next zipper, -1: none
  std::vector<int> queue_lanes;  // per link: the lane it lets go (the pair choice counts its queue)
  std::vector<int> guard_lanes;  // the detector edge's lanes: the guard reads them past meter.detector_pos_m
};
// The guard's reading on a fastsim world: the vehicles past the detectors on the detector edge.
struct GuardReading {
  double speed_sum_mps = 0.0;
  int vehicles = 0;
};
GuardReading guard_reading(const World& w, const StaggerSite& site);

// Throws InputError like meter_site.
StaggerSite stagger_site(const Map& map, double step_length_s, const std::string& detector_edge = "",
                         double detector_pos_m = -1.0);
// The controller of `p` at `site`; throws InputError ("stagger meter: ...") on bad parameters or offsets
// that do not match the light's links.
StaggerController make_stagger_controller(const StaggerParams& p, const StaggerSite& site);

class StaggerMeter : public StepHooks {
 public:
  // Throws InputError like AlineaMeter, or when the offsets do not match the light's links.
  StaggerMeter(const Map& map, const StaggerParams& p, double step_length_s, const std::string& detector_edge = "",
               double detector_pos_m = -1.0);
  void reset() override { ctl_.reset(); }
  void before_step(World& w) override;
  void after_step(const World& w) override;
  const StaggerController& controller() const { return ctl_; }
  const Alinea& alinea() const { return ctl_.alinea(); }
  const std::string& state() const { return ctl_.state(); }  // the state string of the last step
  int partner(int link) const { return ctl_.partner(link); }
  bool guarding() const { return ctl_.guarding(); }
  int light() const { return site_.meter.light; }

 private:
  int queued(const World& w, int link) const;  // vehicles within queue_zone_m of the link's stop line
  StaggerSite site_;
  StaggerController ctl_;
  double queue_zone_m_ = 0.0;
  std::vector<InductionLoop> loops_;
};

}  // namespace fastsim::control
