// A staggered meter's phase, simulator-agnostic like control/alinea.hpp: every link of the meter light
// (one per lane at the lane drop's node 3) shows its own short green once per cycle, at its own offset
// within the cycle, so the lanes release one vehicle each at different times instead of four abreast.
//
// Why: four vehicles released abreast reach the 4->2 zipper together, pair up, and the two pairs reach
// the 2->1 zipper together; a merge that has to interleave two vehicles arriving at once brakes one of
// them, and under Krauss dawdling that braking is what grows into the breakdown (docs/lane_drop_room.md).
// With offsets 0, 1/2, 1/4, 3/4 for lanes 0..3 (lanes 0 and 1 merge, so do 2 and 3; then the two pairs)
// each zipper receives its two lanes' vehicles half a cycle apart, and the last merge a vehicle every
// quarter cycle: a uniform stream at the metering rate.
//
// The cycle is given each step (a fixed one, ALINEA's or the guard's: StaggerController below); the
// phase advances by dt / cycle, so a changed cycle stretches the offsets without a jump.
//
// StaggerController is the whole staggered meter (the phase, the pair choice, the guard, ALINEA's cycle)
// on readings any simulator can take, so that fastsim (control/stagger_meter.hpp) and SUMO (validation/)
// run the same decisions, each from its own vehicles and detectors.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "control/alinea.hpp"

namespace fastsim::control {

class Stagger {
 public:
  // offsets: per link, the start of its green as a fraction of the cycle, in [0, 1).
  // Throws std::invalid_argument on an empty list, an offset outside [0, 1), green <= 0 or yellow < 0.
  Stagger(std::vector<double> offsets, double green_s, double yellow_s);
  void reset() { phase_ = 0.0; }
  int links() const { return static_cast<int>(offsets_.size()); }
  // What link `link` shows during the step about to run, when the cycle is `cycle_s`.
  MeterLight light(int link, double cycle_s) const;
  // After a step of `dt_s` run under a cycle of `cycle_s`.
  void advance(double dt_s, double cycle_s);
  double phase() const { return phase_; }

 private:
  std::vector<double> offsets_;
  double green_s_, yellow_s_;
  double phase_ = 0.0;  // position in the cycle, [0, 1)
};

// The lane drop's default: lanes 0, 2, 1, 3 in turn, a quarter cycle apart.
std::vector<double> default_stagger_offsets(int links);

struct StaggerParams {
  AlineaParams rate;            // the cycle: released_per_green * 3600 / rate
  std::vector<double> offsets;  // per link, fraction of the cycle; empty: default_stagger_offsets
  // The green a link is due goes to its zipper partner (the link whose lane merges with its lane at the
  // next zipper) when the partner has more vehicles queued within `queue_zone_m` of the stop line.
  // The zipper still gets one vehicle per slot, but a slot is not lost to a lane whose queue ran
  // empty while its partner's did not (Poisson arrivals and the lane choice leave the lanes unequal).
  bool pair_choice = false;
  double queue_zone_m = 60.0;
  // With the pair choice: a green that neither the link nor its partner has a vehicle for goes to the
  // link with the most vehicles queued (lowest index on a tie), so that at a demand near the meter's rate
  // a slot is not lost while another zipper's lanes queue. That zipper then receives two vehicles a
  // quarter cycle apart instead of half a cycle.
  bool spare_slots = false;
  // Guard (0: off): while the mean speed of the vehicles past the detectors on the detector edge (the
  // lane drop: the last 180 m before the 2->1 zipper, where its first breakdowns start) is below
  // `guard_speed_mps`, the cycle is `guard_cycle_s` instead of ALINEA's, until that speed is back
  // above `guard_release_mps`. It reacts to the first slow-down of a zipper, before a queue holds.
  double guard_speed_mps = 0.0;
  double guard_release_mps = 0.0;
  double guard_cycle_s = 10.0;
};

// --controller stagger's measured recipe (docs/lane_drop_room.md): a fixed 7 s cycle (ALINEA's rate law with
// gain 0 at 2057 veh/h, the shortest cycle 5 s so that 7 s is allowed), the pair choice with spare slots,
// and the guard (below 14 m/s a 10 s cycle until 17 m/s).
StaggerParams stagger_recipe();

class StaggerController {
 public:
  // partners: per link of the light, its zipper partner link (-1: none); the offsets (p.offsets, or the
  // default for that many links) must be one per link. Throws std::invalid_argument on bad parameters.
  StaggerController(const StaggerParams& p, std::vector<int> partners);
  void reset();

  // The state string ('G', 'y', 'r' per link) for the step about to run. `queued(link)` -> int: the
  // vehicles within queue_zone_m of the link's stop line now; asked only when the pair choice gives a
  // green (a link's and its partner's, at the step the fixed schedule starts the link's green; with the
  // spare slots, when both are empty, every other link's too).
  template <class Queued>
  const std::string& before_step(Queued&& queued);
  // After a step of `dt_s`: the meter detectors' mean occupancy (%) during it and the guard's reading,
  // the sum of the speeds and the number of the vehicles past the detectors on the detector edge now.
  void after_step(double occupancy_pct, double guard_speed_sum_mps, int guard_vehicles, double dt_s);

  bool guard_on() const { return guard_speed_ > 0.0; }  // the guard's reading is used
  bool guarding() const { return guarding_; }
  double step_cycle_s() const { return step_cycle_s_; }  // the cycle the running step is shown under
  const std::string& state() const { return state_; }   // the state string of the last step
  int links() const { return stagger_.links(); }
  int partner(int link) const { return partners_[link]; }
  const Alinea& alinea() const { return alinea_; }
  const Stagger& stagger() const { return stagger_; }

 private:
  void set_state_from_greens();
  Alinea alinea_;
  Stagger stagger_;
  std::vector<int> partners_;
  bool pair_choice_, spare_slots_;
  double green_s_, yellow_s_;
  double guard_speed_, guard_release_, guard_cycle_;
  double step_cycle_s_ = 0.0;
  bool guarding_ = false;
  std::vector<uint8_t> was_green_;     // per link: the fixed schedule showed green in the previous step
  std::vector<double> since_green_s_;  // per link: time since its last green began (pair choice)
  std::string state_;
};

template <class Queued>
const std::string& StaggerController::before_step(Queued&& queued) {
  step_cycle_s_ = guarding_ ? guard_cycle_ : alinea_.cycle_s();
  const int n = links();
  if (!pair_choice_) {
    for (int l = 0; l < n; ++l) {
      const MeterLight m = stagger_.light(l, step_cycle_s_);
      state_[l] = m == MeterLight::Green ? 'G' : m == MeterLight::Yellow ? 'y' : 'r';
    }
    return state_;
  }
  // Greens start where the fixed schedule starts one; each goes to the link or its partner, whichever
  // has more queued (the link itself on a tie).
  for (int l = 0; l < n; ++l) {
    const bool green = stagger_.light(l, step_cycle_s_) == MeterLight::Green;
    if (green && !was_green_[l]) {
      const int p = partners_[l];
      const int ql = queued(l), qp = p >= 0 ? queued(p) : 0;
      int to = p >= 0 && qp > ql ? p : l;
      if (spare_slots_ && ql == 0 && qp == 0) {
        int most = 0;
        for (int k = 0; k < n; ++k) {
          const int qk = k != l && k != p ? queued(k) : 0;
          if (qk > most) most = qk, to = k;
        }
      }
      since_green_s_[to] = 0.0;
    }
    was_green_[l] = green;
  }
  set_state_from_greens();
  return state_;
}

}  // namespace fastsim::control
