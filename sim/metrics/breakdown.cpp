// The breakdown rule and the approach zones it reads (breakdown.hpp).
#include "sim/metrics/breakdown.hpp"

#include <algorithm>

#include "sim/common/error.hpp"

namespace fastsim {

void BreakdownRule::reset() { run_start_s_ = onset_s_ = -1.0; }

void BreakdownRule::observe(double mean_speed_mps, int vehicles, double step_end_s, double dt_s) {
  if (onset_s_ >= 0.0) return;  // the first breakdown is the one reported
  if (vehicles == 0 || mean_speed_mps >= p_.speed_mps) {
    run_start_s_ = -1.0;
    return;
  }
  if (run_start_s_ < 0.0) run_start_s_ = step_end_s - dt_s;
  constexpr double kEps = 1e-9;  // durations are sums of steps
  if (step_end_s - run_start_s_ >= p_.min_duration_s - kEps) onset_s_ = run_start_s_;
}

std::vector<std::vector<BreakdownZone>> breakdown_zones(const Network& net, const Scenario& sc,
                                                        const BreakdownParams& p) {
  if (sc.bottlenecks.empty()) throw InputError(sc.source_file + ": map '" + sc.name + "' lists no bottlenecks");
  std::vector<std::vector<BreakdownZone>> zones;
  for (const Bottleneck& b : sc.bottlenecks) {
    if (b.queue_edges.empty())
      throw InputError(sc.source_file + ": bottleneck '" + b.name + "' has no queue edge");
    std::vector<BreakdownZone> zone;
    for (int lane : net.edges[b.queue_edges.front()].lanes)
      zone.push_back({lane, std::max(0.0, net.lanes[lane].length_m - p.zone_m)});
    zones.push_back(zone);
  }
  return zones;
}

int first_breakdown(const std::vector<BreakdownRule>& rules) {
  int best = -1;
  for (size_t b = 0; b < rules.size(); ++b)
    if (rules[b].broke_down() && (best < 0 || rules[b].onset_s() < rules[best].onset_s())) best = static_cast<int>(b);
  return best;
}

BreakdownDetector::BreakdownDetector(const Network& net, const Scenario& sc, const BreakdownParams& p)
    : zones_(breakdown_zones(net, sc, p)) {
  for (const Bottleneck& b : sc.bottlenecks) {
    rules_.emplace_back(p);
    names_.push_back(b.name);
  }
}

void BreakdownDetector::reset() {
  for (BreakdownRule& r : rules_) r.reset();
}

void BreakdownDetector::observe(const World& w, double dt_s) {
  for (size_t b = 0; b < zones_.size(); ++b) {
    double sum = 0.0;
    int n = 0;
    for (const BreakdownZone& z : zones_[b])
      for (int i : w.lane_vehicles[z.lane])
        if (w.pos_m[i] >= z.from_m) {
          sum += w.speed_mps[i];
          ++n;
        }
    rules_[b].observe(n > 0 ? sum / n : 0.0, n, w.time_s, dt_s);
  }
}

double BreakdownDetector::first_onset_s() const {
  const int b = first_bottleneck();
  return b < 0 ? -1.0 : rules_[b].onset_s();
}

int BreakdownDetector::first_bottleneck() const { return first_breakdown(rules_); }

}  // namespace fastsim
