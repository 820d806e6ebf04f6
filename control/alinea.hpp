// ALINEA (Papageorgiou et al. 1991) as a signal meter, simulator-agnostic: fastsim (control/meter.hpp)
// and SUMO (validation/) feed it the same detector readings and apply the same signal it asks for.
//
// Every cycle k the metering rate follows the occupancy o(k) measured at the bottleneck:
//   r(k) = clamp(r(k-1) + K_R (o_target - o(k)), r_min, r_max).
// The rate is realised by the cycle length with a fixed short green ("one car per green" metering):
// each green (plus yellow) releases about `released_per_green` vehicles, so the cycle is
// released_per_green * 3600 / r, within [min_cycle, max_cycle] (which bound r). A fixed cycle with a
// varying green does not meter here: under Krauss a queue starts so slowly that 1, 2 and 3 s of green
// all release one vehicle per lane (docs/alinea.md).
#pragma once
#include <vector>

namespace fastsim::control {

struct AlineaParams {
  double gain_vph = 100.0;             // K_R, veh/h per occupancy point (lane drop sweep, docs/alinea.md)
  double target_occupancy_pct = 5.5;   // o_target: the occupancy (as SUMO's E1 reads it) at which the merges still flow
  double green_s = 1.0;                // green per cycle
  // Yellow after each green: with none, SUMO's vehicles that meet a sudden red brake at emergency decel
  // and collide (13 collisions in 5 episodes at 1500 veh/h); throughput is the same either way here.
  double yellow_s = 2.0;
  double released_per_green = 4.0;     // vehicles one green releases (one per lane of a 4-lane meter)
  double min_cycle_s = 6.0, max_cycle_s = 20.0;  // 720 .. 2400 veh/h with 4 vehicles per green
  double initial_rate_vph = 1800.0;
};

// Checks the parameters; returns an empty string or what is wrong (one line).
const char* alinea_params_problem(const AlineaParams& p);

enum class MeterLight { Green, Yellow, Red };

// One ended cycle: when it ended, the mean occupancy it measured and the rate and cycle it chose next.
struct AlineaCycle {
  double end_s = 0.0, occupancy_pct = 0.0, rate_vph = 0.0, next_cycle_s = 0.0;
};

class Alinea {
 public:
  explicit Alinea(const AlineaParams& p);  // throws std::invalid_argument on bad parameters
  void reset();
  // What the signal shows during the step that starts `time_in_episode_s` (a multiple of the step).
  MeterLight light(double time_in_episode_s) const;
  // After a step of `dt_s`: the detectors' mean occupancy (%) during it. At the end of a cycle the
  // rate and the next cycle are updated.
  void observe(double occupancy_pct, double dt_s);

  double rate_vph() const { return rate_; }
  double cycle_s() const { return cycle_; }
  double min_rate_vph() const;
  double max_rate_vph() const;
  double last_cycle_occupancy_pct() const { return last_occ_; }
  const AlineaParams& params() const { return p_; }
  // Every cycle since reset, in order (a few hundred per episode): to compare the loop in two simulators.
  const std::vector<AlineaCycle>& cycles() const { return cycles_; }

 private:
  double cycle_for(double rate) const;
  AlineaParams p_;
  double rate_ = 0.0, cycle_ = 0.0;
  double cycle_start_s_ = 0.0, elapsed_s_ = 0.0;
  double occ_sum_ = 0.0, occ_time_ = 0.0, last_occ_ = 0.0;
  std::vector<AlineaCycle> cycles_;
};

}  // namespace fastsim::control
