#include "rl/activation_slots.hpp"

#include <algorithm>

#include "sim/common/error.hpp"

namespace fastsim::rl {

void ActivationSlots::reset(int num_keys) {
  std::fill(key_.begin(), key_.end(), -1);
  mark_.assign(static_cast<size_t>(std::max(0, num_keys)), 0);
}

void ActivationSlots::update(const std::vector<SlotCandidate>& now, std::vector<int>& released,
                             std::vector<SlotActivation>& activated) {
  released.clear();
  activated.clear();
  for (const SlotCandidate& c : now) {
    if (c.key < 0) throw InvariantError("ActivationSlots: negative vehicle key " + std::to_string(c.key));
    if (c.key >= static_cast<int>(mark_.size())) mark_.resize(static_cast<size_t>(c.key) + 1, 0);  // beyond reset()'s
    if (c.in_zone) mark_[c.key] = 1;
  }
  for (int s = 0; s < size(); ++s) {
    if (key_[s] < 0) continue;
    if (mark_[key_[s]] == 0) {
      released.push_back(s);
      key_[s] = -1;
    } else {
      mark_[key_[s]] = 2;
    }
  }
  int free_slot = 0;
  for (int n = 0; n < static_cast<int>(now.size()); ++n) {
    const SlotCandidate& c = now[n];
    if (!c.is_av || mark_[c.key] != 1) continue;
    while (free_slot < size() && key_[free_slot] >= 0) ++free_slot;
    if (free_slot == size()) break;
    key_[free_slot] = c.key;
    mark_[c.key] = 2;
    activated.push_back({free_slot, n});
  }
  for (const SlotCandidate& c : now) mark_[c.key] = 0;  // marks are only ever set on keys of `now`
}

}  // namespace fastsim::rl
