// The sampling error of a figure: how far it would move with another draw of the evaluation
// episodes. A figure pooled from few vehicles (a minor route's 50 released trips, clustered in a few
// congested episodes) moves by more than the 15 % a figure of thousands is held to; SUMO run twice
// with two seeds disagrees with itself there as often as with fastsim (e7706ac's noise floor).
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

namespace fastsim::validation {

constexpr int kBootstrapReplicates = 500;        // the SE to within about 3 % (1 / sqrt(2 B))
constexpr std::uint64_t kBootstrapSeed = 20261217;  // fixed: the report is reproducible
constexpr double kSamplingZ = 2.0;               // a difference within 2 SE (about 95 %) is sampling

// Values of one figure per episode, e.g. the travel times of a route's released vehicles.
using PerEpisode = std::vector<std::vector<double>>;
// Statistics of the values pooled over episodes (the argument may be reordered), e.g. the quartiles.
using PooledStatistics = std::function<std::vector<double>(std::vector<double>&)>;

// The standard error of (statistic of fastsim's pooled values - statistic of SUMO's), one per
// statistic, by a paired bootstrap over episodes: the same episode indices drawn with replacement
// on both sides, since an episode is the same demand realisation in both simulators. Replicates in
// which either side pools no value are skipped; empty with one episode or fewer than 2 usable replicates.
std::vector<double> paired_bootstrap_se(const PerEpisode& fastsim, const PerEpisode& sumo,
                                        const PooledStatistics& statistics,
                                        int replicates = kBootstrapReplicates,
                                        std::uint64_t seed = kBootstrapSeed);

}  // namespace fastsim::validation
