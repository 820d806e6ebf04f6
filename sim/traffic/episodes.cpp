// Episode generation.
#include "sim/traffic/episodes.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/common/error.hpp"

namespace fastsim {
namespace {

// Stream id of an episode: split, condition and index mixed so that no two episodes share a stream.
uint64_t stream_of(const EpisodeId& id) {
  uint64_t cond_bits = 0;
  std::memcpy(&cond_bits, &id.condition_vph, sizeof cond_bits);
  uint64_t x = (static_cast<uint64_t>(id.split) + 1) * 0x9E3779B97F4A7C15ull;
  x ^= splitmix64(cond_bits);
  x ^= static_cast<uint64_t>(id.index) * 0xC2B2AE3D27D4EB4Full;
  return splitmix64(x);
}

struct Profile {
  std::vector<double> knots;         // inflow multipliers at equally spaced times
  std::vector<double> route_shares;  // perturbed and renormalised
};

Profile draw_profile(const Scenario& sc, const EpisodeSetConfig& cfg, Rng& rng) {
  Profile p;
  const int k = std::max(2, cfg.flow_knots);
  for (int i = 0; i < k; ++i) p.knots.push_back(1.0 + cfg.flow_variation * (2.0 * rng.uniform() - 1.0));
  double sum = 0.0;
  for (const Route& r : sc.routes) {
    p.route_shares.push_back(r.share * (1.0 + cfg.split_variation * (2.0 * rng.uniform() - 1.0)));
    sum += p.route_shares.back();
  }
  for (double& s : p.route_shares) s /= sum;
  return p;
}

// Cosine interpolation between knots: smooth, and within the knots' range.
double multiplier_at(const std::vector<double>& knots, double t_s, double duration_s) {
  const double x = std::clamp(t_s / duration_s, 0.0, 1.0) * (knots.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), knots.size() - 2);
  const double f = x - i;
  const double w = 0.5 - 0.5 * std::cos(3.141592653589793 * f);
  return knots[i] * (1.0 - w) + knots[i + 1] * w;
}

}  // namespace

uint64_t episode_stream(const EpisodeId& id) { return stream_of(id); }

const char* split_name(EpisodeSplit s) { return s == EpisodeSplit::Train ? "train" : "eval"; }

EpisodeSplit parse_split(const std::string& s) {
  if (s == "train") return EpisodeSplit::Train;
  if (s == "eval") return EpisodeSplit::Eval;
  throw InputError("unknown episode split '" + s + "' (use train or eval)");
}

EpisodeId train_episode(const Scenario& sc, const EpisodeSetConfig& cfg, int index) {
  if (index < 0 || index >= cfg.train_size)
    throw InputError("training episode " + std::to_string(index) + " out of range [0, " +
                     std::to_string(cfg.train_size) + ")");
  if (sc.demand_levels_vph.empty()) throw InputError(sc.source_file + ": no demand levels");
  return {EpisodeSplit::Train, sc.demand_levels_vph[index % sc.demand_levels_vph.size()], index};
}

EpisodeId eval_episode(const EpisodeSetConfig& cfg, double condition_vph, int index) {
  if (index < 0 || index >= cfg.eval_size)
    throw InputError("evaluation episode " + std::to_string(index) + " out of range [0, " +
                     std::to_string(cfg.eval_size) + ")");
  if (!(condition_vph > 0.0)) throw InputError("the input rate of an evaluation condition must be positive");
  return {EpisodeSplit::Eval, condition_vph, index};
}

double inflow_multiplier(const EpisodeSetConfig& cfg, const EpisodeId& id, double t_s) {
  Rng rng(cfg.seed, stream_of(id));
  return multiplier_at(draw_profile(Scenario{}, cfg, rng).knots, t_s, cfg.duration_s);
}

void generate_episode(const Scenario& sc, const EpisodeSetConfig& cfg, const EpisodeId& id,
                      std::vector<TripSpec>& out) {
  Rng rng(cfg.seed, stream_of(id));
  const Profile prof = draw_profile(sc, cfg, rng);
  const double q0 = id.condition_vph;
  draw_arrivals(
      sc, [&](int r, int t) { return q0 * multiplier_at(prof.knots, t + 0.5, cfg.duration_s) * prof.route_shares[r]; },
      cfg.duration_s, cfg.av_share, cfg.conservative_avs, rng, out);
}

}  // namespace fastsim
