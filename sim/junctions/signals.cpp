// Traffic signals: program switching, the state command, and the stop rule at red and yellow.
#include "sim/junctions/signals.hpp"

#include "sim/models/braking.hpp"
#include "sim/common/error.hpp"
#include "sim/step/world.hpp"

namespace fastsim {
namespace {

void show(World& w, int tl, const std::string& state) {
  w.signal_state[tl] = state;
  const TrafficLight& light = w.net.traffic_lights[tl];
  for (size_t k = 0; k < light.links.size(); ++k)
    if (light.links[k] >= 0) w.link_signal[light.links[k]] = signal_state_of(state[k], light.id);
}

}  // namespace

SignalState signal_state_of(char letter, const std::string& where) {
  switch (letter) {
    case 'G': return SignalState::Green;
    case 'y':
    case 'Y': return SignalState::Yellow;
    case 'r':
    case 'u': return SignalState::Red;  // SUMO's red-yellow is red for the vehicles
    case 'O':
    case 'o': return SignalState::Off;
    default:
      throw InputError(where + ": signal state letter '" + std::string(1, letter) +
                       "' is not modelled (fastsim models G, y/Y, r/u and O/o; not g or s)");
  }
}

void check_signal_state(const TrafficLight& tl, const std::string& state, const std::string& where) {
  if (state.size() != tl.links.size())
    throw InputError(where + ": state '" + state + "' of traffic light '" + tl.id + "' has " +
                     std::to_string(state.size()) + " letters; the light controls " + std::to_string(tl.links.size()) +
                     " links");
  for (char c : state) signal_state_of(c, where);
}

void reset_signals(World& w) {
  std::fill(w.link_signal.begin(), w.link_signal.end(), SignalState::Off);
  std::fill(w.link_av_stop.begin(), w.link_av_stop.end(), 0);
  for (size_t tl = 0; tl < w.net.traffic_lights.size(); ++tl) {
    const TrafficLight& light = w.net.traffic_lights[tl];
    w.signal_phase[tl] = 0;
    w.signal_phase_end_s[tl] = light.phases.front().duration_s;
    w.signal_external[tl] = 0;
    show(w, static_cast<int>(tl), light.phases.front().state);
  }
}

void switch_signals(World& w) {
  for (size_t tl = 0; tl < w.net.traffic_lights.size(); ++tl) {
    if (w.signal_external[tl]) continue;
    const TrafficLight& light = w.net.traffic_lights[tl];
    int phase = w.signal_phase[tl];
    const int before = phase;
    // Phase ends are sums of the durations, compared with the step-count time (no drift).
    while (w.time_s >= w.signal_phase_end_s[tl] - 1e-9) {
      phase = (phase + 1) % static_cast<int>(light.phases.size());
      w.signal_phase_end_s[tl] += light.phases[phase].duration_s;
    }
    if (phase != before) {
      w.signal_phase[tl] = phase;
      show(w, static_cast<int>(tl), light.phases[phase].state);
    }
  }
}

void set_signal_state(World& w, int tl, const std::string& state) {
  if (tl < 0 || tl >= static_cast<int>(w.net.traffic_lights.size()))
    throw InputError("set_signal_state: unknown traffic light index " + std::to_string(tl));
  check_signal_state(w.net.traffic_lights[tl], state, "set_signal_state");
  w.signal_external[tl] = 1;
  show(w, tl, state);
}

void set_av_stop(World& w, int link, bool stop) {
  if (link < 0 || link >= static_cast<int>(w.net.links.size()))
    throw InputError("set_av_stop: unknown link index " + std::to_string(link));
  w.link_av_stop[link] = stop ? 1 : 0;
}

bool signal_stops(const World& w, int i, int link, double dist_m) {
  const SignalState s = w.link_signal[link];
  if (s == SignalState::Red) return true;
  const bool av_stop = w.link_av_stop[link] && w.kind[i] != static_cast<uint8_t>(VehicleKind::Human);
  if (s != SignalState::Yellow && !av_stop) return false;
  // SUMO's yellow rule: stop when the stop line is beyond the braking distance at decel (or when
  // slower than one step's braking).
  const double v = w.speed_mps[i], b = w.type_of(i).decel_mps2, dt = w.cfg.step_length_s;
  return dist_m > brake_gap_euler(v, b, 0.0, dt) || v < b * dt;
}

}  // namespace fastsim
