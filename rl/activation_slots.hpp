// The stable AV slots of SPEC 5, simulator-neutral, so that fastsim's env and the SUMO side of
// validation (a policy driving SUMO's AVs, issue 21) activate the same AVs into the same slots. Each
// side reports its vehicles in state-row order, each with a key naming the vehicle for its whole trip
// (the trip's index in the episode: fastsim's trip, SUMO's vehicle id of the exported episode), whether
// it is an AV and whether it is inside an activation zone now.
#pragma once
#include <cstdint>
#include <vector>

namespace fastsim::rl {

struct SlotCandidate {
  int key = -1;          // >= 0 (best below reset()'s num_keys), unique among the vehicles present
  bool is_av = false;
  bool in_zone = false;  // inside an activation zone (and still on the road)
};

// An AV activated into `slot`: the candidate (index into the update's vehicles) it came from.
struct SlotActivation {
  int slot = -1;
  int candidate = -1;
};

class ActivationSlots {
 public:
  explicit ActivationSlots(int n_slots) : key_(n_slots, -1) {}
  int size() const { return static_cast<int>(key_.size()); }
  // Empties every slot; keys of the next episode lie in [0, num_keys).
  void reset(int num_keys);
  int key(int slot) const { return key_[slot]; }  // -1: empty
  // Frees the slots whose vehicle is no longer in a zone (or gone: not among `now`) and lists them in
  // `released`; then fills the lowest free slots with the AVs of `now` in a zone that hold none, in the
  // order of `now`, listing them in `activated` (AVs beyond the last slot keep driving by default).
  // Allocates nothing while the keys stay below reset()'s num_keys.
  void update(const std::vector<SlotCandidate>& now, std::vector<int>& released,
              std::vector<SlotActivation>& activated);

 private:
  std::vector<int> key_;       // per slot
  std::vector<uint8_t> mark_;  // per key, scratch of update(): 1 in a zone now, 2 holds a slot
};

}  // namespace fastsim::rl
