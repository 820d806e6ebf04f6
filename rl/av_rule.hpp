// Hand-written AV controllers (no learning) behind one interface, so that evaluation and the trainer's
// teacher run any of them: the hold rule (an inflow meter made of AVs, rl/av_hold_rule.hpp) and the
// yield rule (courtesy at priority junctions, rl/av_yield_rule.hpp).
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "rl/env.hpp"

namespace fastsim::rl {

class AvRule {
 public:
  virtual ~AvRule() = default;
  virtual void reset() = 0;  // a new episode begins
  // Writes actions[N] for the env's activated AVs (-1 for empty slots).
  virtual void act(const Env& env, int32_t* actions) = 0;
};

}  // namespace fastsim::rl
