// The actions an environment applied since its episode began, kept so that a checkpoint taken in the
// middle of an episode resumes exactly: the episode is started again from its id and the logged actions
// are applied once more (the world is deterministic given its episode and the actions). One step is N
// characters, one per AV slot: '0' + action, '.' for none.
#pragma once
#include <cstdint>
#include <string>

namespace fastsim::rl {

class EpisodeReplay {
 public:
  explicit EpisodeReplay(int slots = 0) : n_(slots) {}
  void append(const int32_t* actions);  // one step's actions[N] (-1: none)
  void clear() { log_.clear(); }
  int steps() const { return n_ > 0 ? static_cast<int>(log_.size()) / n_ : 0; }
  void actions(int step, int32_t* out) const;  // step's actions into out[N]
  const std::string& text() const { return log_; }
  // From a checkpoint; InputError naming `what` when it is not whole steps of valid characters.
  void set_text(const std::string& text, const std::string& what);

 private:
  int n_;
  std::string log_;
};

}  // namespace fastsim::rl
