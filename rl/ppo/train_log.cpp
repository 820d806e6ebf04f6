// train.csv rows.
#include "rl/ppo/train_log.hpp"

#include <sstream>

namespace fastsim::rl {

const char* const kTrainCsvHeader =
    "iteration,env_steps,wall_s,env_steps_per_s,mean_reward,episodes_finished,episodes_total,"
    "episode_throughput_pct,nc_throughput_pct,policy_loss,value_loss,explained_variance,entropy_per_av,kl_per_av,"
    "clip_fraction,grad_norm,updates,decisions_with_avs,avs_per_decision,share_left,share_right,share_speed_0,"
    "share_speed_033,share_speed_066,share_speed_1,lr,entropy_coef,teacher,kl_coef,kl_ref_per_av";

std::string csv_row(const IterationLog& l) {
  std::ostringstream row;
  row.precision(8);
  row << l.iteration << ',' << l.env_steps << ',' << l.wall_s << ',' << l.env_steps_per_s << ',' << l.mean_reward
      << ',' << l.episodes_finished << ',' << l.episodes_total << ',' << l.episode_throughput_pct << ','
      << l.nc_throughput_pct << ',' << l.policy_loss << ',' << l.value_loss << ',' << l.explained_variance << ','
      << l.entropy_per_av << ',' << l.kl_per_av << ',' << l.clip_fraction << ',' << l.grad_norm << ',' << l.updates
      << ',' << l.decisions_with_avs << ',' << l.avs_per_decision;
  for (double s : l.action_share) row << ',' << s;
  row << ',' << l.lr << ',' << l.entropy_coef << ',' << (l.teacher ? 1 : 0) << ',' << l.kl_coef << ','
      << l.kl_ref_per_av;
  return row.str();
}

}  // namespace fastsim::rl
