#include "validation/sampling.hpp"

#include <algorithm>
#include <cmath>

#include "sim/common/rng.hpp"

namespace fastsim::validation {

std::vector<double> paired_bootstrap_se(const PerEpisode& fastsim, const PerEpisode& sumo,
                                        const PooledStatistics& statistics, int replicates,
                                        std::uint64_t seed) {
  const size_t episodes = std::min(fastsim.size(), sumo.size());
  std::vector<double> sum, sum_sq;
  int used = 0;
  if (episodes >= 2) {
    Rng rng(seed);
    std::vector<double> f, s;
    for (int b = 0; b < replicates; ++b) {
      f.clear();
      s.clear();
      for (size_t k = 0; k < episodes; ++k) {
        const size_t e = static_cast<size_t>(rng.next_u64() % episodes);  // bias < 1e-17 for 20 episodes
        f.insert(f.end(), fastsim[e].begin(), fastsim[e].end());
        s.insert(s.end(), sumo[e].begin(), sumo[e].end());
      }
      if (f.empty() || s.empty()) continue;
      const std::vector<double> sf = statistics(f), ss = statistics(s);
      if (sum.empty()) sum.assign(sf.size(), 0.0), sum_sq.assign(sf.size(), 0.0);
      for (size_t i = 0; i < sf.size(); ++i) {
        const double d = sf[i] - ss[i];
        sum[i] += d;
        sum_sq[i] += d * d;
      }
      ++used;
    }
  }
  if (used < 2) return {};
  std::vector<double> se(sum.size(), 0.0);
  for (size_t i = 0; i < se.size(); ++i) {
    const double m = sum[i] / used;
    se[i] = std::sqrt(std::max(0.0, (sum_sq[i] - used * m * m) / (used - 1)));
  }
  return se;
}

}  // namespace fastsim::validation
