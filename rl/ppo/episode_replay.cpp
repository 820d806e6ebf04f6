#include "rl/ppo/episode_replay.hpp"

#include "rl/env_config.hpp"
#include "sim/common/error.hpp"

namespace fastsim::rl {

void EpisodeReplay::append(const int32_t* actions) {
  for (int k = 0; k < n_; ++k) log_.push_back(actions[k] < 0 ? '.' : static_cast<char>('0' + actions[k]));
}

void EpisodeReplay::actions(int step, int32_t* out) const {
  const size_t at = static_cast<size_t>(step) * n_;
  for (int k = 0; k < n_; ++k) out[k] = log_[at + k] == '.' ? -1 : log_[at + k] - '0';
}

void EpisodeReplay::set_text(const std::string& text, const std::string& what) {
  if (n_ <= 0 || text.size() % static_cast<size_t>(n_) != 0)
    throw InputError(what + ": the episode's action log is not whole steps of " + std::to_string(n_) + " slots");
  for (char ch : text)
    if (ch != '.' && !(ch >= '0' && ch < '0' + kActions))
      throw InputError(what + ": the episode's action log holds an unknown action '" + std::string(1, ch) + "'");
  log_ = text;
}

}  // namespace fastsim::rl
