// Configuration of the RL environment (SPEC §5): penetration, observation range, reward form, episodes.
#pragma once
#include <cstdint>

#include "sim/traffic/episodes.hpp"
#include "sim/step/world.hpp"

namespace fastsim::rl {

constexpr int kFeatures = 8;  // (x, y, sin a, cos a, v, l, c, t) per vehicle
constexpr int kActions = 6;   // change left, change right, target speed 0, 0.33, 0.66, 1 x limit
constexpr int kActionLeft = 0, kActionRight = 1, kFirstSpeedAction = 2;
constexpr int kFullSpeedAction = kFirstSpeedAction + 3;  // target speed = the limit
constexpr double kSpeedActionFractions[4] = {0.0, 0.33, 0.66, 1.0};
constexpr double kTravelTimeScale_s = 300.0;  // feature t = AV travel time / 300

// What a speed action's fraction multiplies. Limit: the lane's speed limit (a driver whose speedFactor
// exceeds 1, half of them, is slowed by "full speed"). Driver: the vehicle's own allowed speed, the
// lane's limit times its speedFactor (SUMO's allowed speed), so that full speed is no cap at all and an
// activated AV at full speed drives as it would without control.
enum class SpeedReference : uint8_t { Limit, Driver };

// r_t = sum_i (eta_b + eta_a tau_i) (PerVehicle), or eta_b + eta_a sum_i tau_i as the paper writes it
// (Paper; 0 when nobody is released), over the vehicles released during the decision step.
enum class RewardForm : uint8_t { PerVehicle, Paper };

struct EnvConfig {
  double av_share = 0.2;
  bool conservative_avs = false;
  double obs_range_m = 100.0;
  double eta_b = 1.0;
  double eta_a = 1.0 / 300.0;  // per second of travel time
  RewardForm reward_form = RewardForm::PerVehicle;
  double decision_interval_s = 1.0;
  double lane_change_request_s = 5.0;
  SpeedReference speed_reference = SpeedReference::Driver;  // docs/tuning.md: the A/B of the two
  // false: no AV is ever activated, so every vehicle follows the driver model (no control, NC); AVs
  // with policy_controlled set would lose their speed-gain and keep-right changes even without actions.
  bool control_avs = true;
  // CVTSC (SPEC 8): the policy's slots are the map's movements (rl/movements.hpp) instead of activated
  // AVs; each decision sets every movement's virtual signal (speed action 0: stop, full speed: go), which
  // only AVs obey. The movements are the last rows of the state, seeing every vehicle. No AV is activated.
  bool virtual_signals = false;
  EpisodeSplit split = EpisodeSplit::Train;
  double eval_condition_vph = 0.0;  // the input rate of the evaluation episodes (split eval)
  EpisodeSetConfig episodes;        // seed, duration, variation (av_share / conservative copied in)
  SimConfig sim;
};

}  // namespace fastsim::rl
