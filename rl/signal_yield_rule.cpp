// The yield rule as virtual signals.
#include "rl/signal_yield_rule.hpp"

#include "sim/common/error.hpp"

namespace fastsim::rl {

SignalYieldRule::SignalYieldRule(const AvYieldParams& p) : p_(p) {
  if (!(p.max_hold_s > 0)) throw InputError("--yield-max-hold must be > 0 s");
  if (!(p.waiting_s >= 0)) throw InputError("--yield-waiting must be >= 0 s");
}

void SignalYieldRule::reset() {
  stopped_s_.clear();
  going_s_.clear();
}

void SignalYieldRule::act(const Env& env, int32_t* actions) {
  if (!env.config().virtual_signals)
    throw InputError("the signal-yield rule sets virtual signals: it runs with --controller cvtsc");
  const World& w = env.world();
  const std::vector<Movement>& ms = env.movements();
  if (stopped_s_.size() != ms.size()) {
    stopped_s_.assign(ms.size(), 0.0);
    going_s_.assign(ms.size(), p_.max_hold_s);
  }
  std::fill(actions, actions + env.N(), -1);
  const double dt = env.config().decision_interval_s;
  for (size_t m = 0; m < ms.size(); ++m) {
    bool someone_waits = false;
    for (int link : ms[m].links) {
      const int lane = w.net.links[link].from_lane;
      for (int j = 0; j < w.capacity && !someone_waits; ++j)
        someone_waits = w.alive[j] && waits_to_cross(w, j, lane, p_.waiting_s);
    }
    // Stop while someone waits, up to max_hold; then go at least as long.
    const bool may_stop = stopped_s_[m] > 0.0 ? stopped_s_[m] < p_.max_hold_s : going_s_[m] >= p_.max_hold_s;
    if (someone_waits && may_stop) {
      actions[m] = kFirstSpeedAction;
      stopped_s_[m] += dt;
      going_s_[m] = 0.0;
    } else {
      actions[m] = kFullSpeedAction;
      stopped_s_[m] = 0.0;
      going_s_[m] += dt;
    }
  }
}

}  // namespace fastsim::rl
