// Traffic signals (SPEC 2): static programs from the net run by themselves; a controller (ALINEA, or
// SUMO via libsumo on the other side) may set a light's state string instead, from then on. The
// per-link result is what plan_speeds reads: red = stop at the stop line, yellow = stop if still able
// to (SUMO's rule: the distance exceeds the braking distance at decel), green/off = the link's own
// right of way.
#pragma once
#include <string>

#include "sim/net/network.hpp"

namespace fastsim {

struct World;

// The state one SUMO link-state letter means; throws InputError (naming `where`) for a letter fastsim
// does not model.
SignalState signal_state_of(char letter, const std::string& where);
// Checks a whole state string against a light (length = its links, every letter modelled).
void check_signal_state(const TrafficLight& tl, const std::string& state, const std::string& where);

// Step phase: static programs advance to the phase of the current time; every link's signal state
// is written into w.link_signal.
void switch_signals(World& w);
// Resets every light to the start of its program (World::reset).
void reset_signals(World& w);

// Command (SUMO's trafficlight.setRedYellowGreenState): light `tl` shows `state` from the next step
// on, and its static program stops. Throws InputError on a bad index or state string.
void set_signal_state(World& w, int tl, const std::string& state);

// Command (a virtual traffic signal, SPEC 8's CVTSC): link `link` shows stop (or go) to automated
// vehicles only, from the next step on; human drivers keep the link's own right of way. An AV stops for
// it as for yellow (if it still can at its deceleration; else it passes). World::reset clears them all.
// Throws InputError on a bad link index.
void set_av_stop(World& w, int link, bool stop);

// Whether a vehicle at speed v, `dist_m` before a link, must stop for its signal this step (a real
// light's, or an AV's virtual one).
bool signal_stops(const World& w, int vehicle, int link, double dist_m);

}  // namespace fastsim
