// Per-edge action shares and stop-vs-drive advantages of a rollout (decision_diagnostics.hpp).
#include "rl/ppo/decision_diagnostics.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "rl/env_config.hpp"

namespace fastsim::rl {
namespace {

struct Moments {
  long long n = 0;
  double sum = 0.0, sq = 0.0;
  void add(double x) {
    ++n;
    sum += x;
    sq += x * x;
  }
  Moments plus(const Moments& o) const { return {n + o.n, sum + o.sum, sq + o.sq}; }
  double mean() const { return n ? sum / n : 0.0; }
  double se() const {
    if (n < 2) return 0.0;
    const double m = mean(), var = (sq - n * m * m) / (n - 1);
    return std::sqrt(std::max(0.0, var) / n);
  }
};

struct EdgeTally {
  long long decisions = 0, rule_stops = 0;
  std::array<long long, kActions> counts{};
  Moments stop, drive, stop_rule, drive_rule;  // *_rule: in states where the reference rule stops
};

void append(std::string& s, const char* fmt, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  s += buf;
}

void append_moments(std::string& s, const Moments& m) {
  append(s, ",%.0f", static_cast<double>(m.n));
  append(s, ",%.5f", m.mean());
  append(s, ",%.5f", m.se());
}

}  // namespace

const char* const kDiagnosticsCsvHeader =
    "iteration,env_steps,edge,decisions,share_left,share_right,share_v0,share_v033,share_v066,share_v1,"
    "stop_n,stop_adv,stop_adv_se,drive_n,drive_adv,drive_adv_se,rule_stop_share,"
    "rule_stop_stop_n,rule_stop_stop_adv,rule_stop_stop_adv_se,rule_stop_drive_n,rule_stop_drive_adv,"
    "rule_stop_drive_adv_se";

std::vector<std::string> diagnostic_rows(int iteration, long long env_steps, const Network& net,
                                         const RolloutDecisions& d) {
  std::map<int, EdgeTally> by_edge;  // ordered: rows in network order
  for (int i = 0; i < d.n; ++i)
    for (int k = 0; k < d.N; ++k) {
      const size_t j = static_cast<size_t>(i) * d.N + k;
      const int a = d.actions[j], e = d.edges[j];
      if (a < 0 || e < 0) continue;
      EdgeTally& t = by_edge[e];
      ++t.decisions;
      ++t.counts[a];
      const bool rule_stop = d.rule_stop && d.rule_stop[j] == 1;
      t.rule_stops += rule_stop;
      if (a == kFirstSpeedAction) (rule_stop ? t.stop_rule : t.stop).add(d.adv[i]);
      if (a == kFullSpeedAction) (rule_stop ? t.drive_rule : t.drive).add(d.adv[i]);
    }
  std::vector<std::string> rows;
  for (const auto& [e, t] : by_edge) {
    // stop / drive over all states; the rule's split separately.
    const Moments stop_all = t.stop.plus(t.stop_rule), drive_all = t.drive.plus(t.drive_rule);
    std::string row = std::to_string(iteration) + "," + std::to_string(env_steps) + "," + net.edges[e].id + "," +
                      std::to_string(t.decisions);
    for (int a = 0; a < kActions; ++a) append(row, ",%.4f", static_cast<double>(t.counts[a]) / t.decisions);
    append_moments(row, stop_all);
    append_moments(row, drive_all);
    if (d.rule_stop) {
      append(row, ",%.4f", static_cast<double>(t.rule_stops) / t.decisions);
      append_moments(row, t.stop_rule);
      append_moments(row, t.drive_rule);
    } else {
      row += ",,,,,,,";
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace fastsim::rl
