// GAE with truncation bootstrap, and advantage normalisation over activated-AV decisions.
#include "rl/ppo/advantages.hpp"

#include <cmath>

namespace fastsim::rl {

void compute_gae(const RolloutColumns& r, double gamma, double lambda, std::vector<double>& adv,
                 std::vector<double>& ret) {
  const int n = r.B * r.T;
  adv.assign(n, 0.0);
  ret.assign(n, 0.0);
  for (int b = 0; b < r.B; ++b) {
    double next_value = (*r.bootstrap)[b], gae = 0.0;
    for (int t = r.T - 1; t >= 0; --t) {
      const int i = t * r.B + b;
      if ((*r.truncated)[i]) {
        next_value = (*r.final_value)[i];
        gae = 0.0;
      }
      const double delta = (*r.reward)[i] + gamma * next_value - (*r.value)[i];
      gae = delta + gamma * lambda * gae;
      adv[i] = gae;
      ret[i] = gae + (*r.value)[i];
      next_value = (*r.value)[i];
    }
  }
}

void normalize_advantages(std::vector<double>& adv, const std::vector<int>& num_avs) {
  constexpr double kStdFloor = 1e-8;  // all-equal advantages: shift only
  double mean = 0.0, sq = 0.0;
  int n = 0;
  for (size_t i = 0; i < adv.size(); ++i)
    if (num_avs[i] > 0) {
      mean += adv[i];
      ++n;
    }
  if (n == 0) return;
  mean /= n;
  for (size_t i = 0; i < adv.size(); ++i)
    if (num_avs[i] > 0) sq += (adv[i] - mean) * (adv[i] - mean);
  const double sd = std::sqrt(sq / n) + kStdFloor;
  for (size_t i = 0; i < adv.size(); ++i)
    if (num_avs[i] > 0) adv[i] = (adv[i] - mean) / sd;
}

double explained_variance(const std::vector<double>& ret, const std::vector<double>& value) {
  const size_t n = ret.size();
  if (n == 0) return 0.0;
  double mr = 0.0, md = 0.0;
  for (size_t i = 0; i < n; ++i) {
    mr += ret[i];
    md += ret[i] - value[i];
  }
  mr /= n;
  md /= n;
  double vr = 0.0, vd = 0.0;
  for (size_t i = 0; i < n; ++i) {
    vr += (ret[i] - mr) * (ret[i] - mr);
    vd += (ret[i] - value[i] - md) * (ret[i] - value[i] - md);
  }
  return vr > 0 ? 1.0 - vd / vr : 0.0;
}

}  // namespace fastsim::rl
