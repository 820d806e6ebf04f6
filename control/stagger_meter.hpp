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
  // The green a link is due goes to its zipper partner (the link whose lane merges with its lane at the
  // next zipper) when the partner has more vehicles queued within `queue_zone_m` of the stop line.
  // The zipper still gets one vehicle per slot, but a slot is not lost to a lane whose queue ran
  // empty while its partner's did not (Poisson arrivals and the lane choice leave the lanes unequal).
  bool pair_choice = false;
  double queue_zone_m = 60.0;
  // Guard (0: off): while the mean speed of the vehicles past the detectors on the detector edge (the
  // lane drop: the last 180 m before the 2->1 zipper, where its first breakdowns start) is below
  // `guard_speed_mps`, the cycle is `guard_cycle_s` instead of ALINEA's, until that speed is back
  // above `guard_release_mps`. It reacts to the first slow-down of a zipper, before a queue holds.
  double guard_speed_mps = 0.0;
  double guard_release_mps = 0.0;
  double guard_cycle_s = 10.0;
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
  int partner(int link) const { return partner_[link]; }
  bool guarding() const { return guarding_; }


 private:
  int queued(const World& w, int link) const;  // vehicles within queue_zone_m of the link's stop line
  Alinea alinea_;
  Stagger stagger_;
  int light_ = -1;
  double step_cycle_s_ = 0.0;  // the cycle the running step was shown under
  bool pair_choice_ = false;
  double queue_zone_m_ = 0.0, green_s_ = 0.0, yellow_s_ = 0.0;
  std::vector<int> partner_;        // per link: its zipper partner, -1: none
  std::vector<int> queue_lane_;     // per link: the lane it lets go
  std::vector<uint8_t> was_green_;  // per link: the fixed schedule showed green in the previous step
  std::vector<double> since_green_s_;  // per link: time since its last green began (pair choice)
  double guard_speed_ = 0.0, guard_release_ = 0.0, guard_cycle_ = 0.0;
  std::vector<int> guard_lanes_;
  double guard_from_m_ = 0.0;
  bool guarding_ = false;
  std::string state_;
  std::vector<InductionLoop> loops_;
};

}  // namespace fastsim::control
