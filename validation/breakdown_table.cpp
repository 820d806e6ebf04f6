// The breakdown table of validate-against-sumo (validation/breakdown_table.hpp).
#include "validation/breakdown_table.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"

namespace fastsim::validation {
namespace fs = std::filesystem;
namespace {

std::string controller_name(const std::string& controller) {
  return controller == "nc" ? "NC" : controller == "alinea" ? "ALINEA" : controller;
}

std::string share_cell(const BreakdownShare& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f %% (%d/%d)", s.pct, s.broke_down, s.episodes);
  return buf;
}

// "node 5 zipper 2->1 lanes 9 / 10": for each bottleneck that broke down first in either simulator, in
// how many episodes it did in fastsim / SUMO.
std::string first_cell(const BreakdownCondition& c, const BreakdownShare& f, const BreakdownShare& s) {
  std::string out;
  for (size_t b = 0; b < c.bottlenecks.size(); ++b) {
    if (f.first[b] == 0 && s.first[b] == 0) continue;
    out += (out.empty() ? "" : "; ") + c.bottlenecks[b] + " " + std::to_string(f.first[b]) + " / " +
           std::to_string(s.first[b]);
  }
  return out.empty() ? "-" : out;
}

}  // namespace

BreakdownShare breakdown_share(const std::vector<CaseBreakdown>& episodes, int bottlenecks,
                               const std::vector<double>& outflow_vph) {
  if (!outflow_vph.empty() && outflow_vph.size() != episodes.size())
    throw InvariantError("breakdown table: " + std::to_string(outflow_vph.size()) + " outflows for " +
                         std::to_string(episodes.size()) + " episodes");
  BreakdownShare s;
  s.episodes = static_cast<int>(episodes.size());
  s.first.assign(bottlenecks, 0);
  double onset_sum = 0.0, free_sum = 0.0;
  for (size_t k = 0; k < episodes.size(); ++k) {
    const CaseBreakdown& e = episodes[k];
    if (!e.broke_down()) {
      if (!outflow_vph.empty()) free_sum += outflow_vph[k];
      continue;
    }
    if (e.bottleneck >= bottlenecks)
      throw InvariantError("breakdown of bottleneck " + std::to_string(e.bottleneck) + " on a map of " +
                           std::to_string(bottlenecks));
    ++s.broke_down;
    ++s.first[e.bottleneck];
    onset_sum += e.onset_s;
  }
  if (s.episodes > 0) s.pct = 100.0 * s.broke_down / s.episodes;
  if (s.broke_down > 0) s.mean_onset_s = onset_sum / s.broke_down;
  if (!outflow_vph.empty() && s.broke_down < s.episodes) s.free_outflow_vph = free_sum / (s.episodes - s.broke_down);
  return s;
}

void write_breakdown_table(const std::string& dir, const std::string& command, const BreakdownParams& p,
                           const std::vector<BreakdownCondition>& conditions) {
  std::ostringstream md, csv;
  md << "# Breakdowns, both simulators\n\n`" << command << "`\n\n"
     << "A bottleneck breaks down at the start of the first run of at least " << p.min_duration_s
     << " s in which the mean speed of the vehicles in its approach zone (the last " << p.zone_m
     << " m of every lane of its first queue edge, all of a shorter lane) stays below " << p.speed_mps
     << " m/s; an empty zone ends a run (sim/metrics/breakdown.hpp). Both simulators apply the same rule after "
        "every step to their own vehicles on the same lanes. broke down: the episodes in which some bottleneck "
        "broke down; onset: the mean time of the first breakdown over those episodes (-1: none); first: which "
        "bottleneck broke down first, in how many episodes (fastsim / SUMO); free out: the mean outflow (veh/h "
        "after the warm-up) of the episodes that never broke down (-1: none), at a demand above the merges' "
        "capacity the breakdown-free capacity under the controller's inflow pattern.\n\n"
     << "| map | controller | veh/h | broke down fastsim | onset s fastsim | free out fastsim | broke down SUMO | "
        "onset s SUMO | free out SUMO | first (fastsim / SUMO) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
  csv << "map,controller,demand_vph,simulator,episodes,broke_down,breakdown_pct,mean_onset_s,free_outflow_vph\n";
  std::printf("  %-10s %-10s %8s %16s %16s\n", "breakdowns", "controller", "veh/h", "fastsim % onset", "SUMO % onset");
  for (const BreakdownCondition& c : conditions) {
    const int n = static_cast<int>(c.bottlenecks.size());
    const BreakdownShare f = breakdown_share(c.fastsim, n, c.fastsim_outflow_vph),
                         s = breakdown_share(c.sumo, n, c.sumo_outflow_vph);
    char line[320];
    std::snprintf(line, sizeof line, "| %s | %s | %.0f | %s | %.0f | %.0f | %s | %.0f | %.0f | ", c.map.c_str(),
                  controller_name(c.controller).c_str(), c.demand_vph, share_cell(f).c_str(), f.mean_onset_s,
                  f.free_outflow_vph, share_cell(s).c_str(), s.mean_onset_s, s.free_outflow_vph);
    md << line << first_cell(c, f, s) << " |\n";
    for (int side = 0; side < 2; ++side) {
      const BreakdownShare& x = side ? s : f;
      csv << c.map << ',' << c.controller << ',' << c.demand_vph << ',' << (side ? "sumo" : "fastsim") << ','
          << x.episodes << ',' << x.broke_down << ',' << x.pct << ',' << x.mean_onset_s << ',' << x.free_outflow_vph
          << '\n';
    }
    std::printf("  %-10s %-10s %8.0f %9.0f %6.0f %9.0f %6.0f\n", c.map.c_str(), controller_name(c.controller).c_str(),
                c.demand_vph, f.pct, f.mean_onset_s, s.pct, s.mean_onset_s);
  }
  auto write = [&](const char* name, const std::string& text) {
    AtomicFile f((fs::path(dir) / name).string());
    f.stream() << text;
    f.commit();
  };
  write("breakdown.md", md.str());
  write("breakdown.csv", csv.str());
}

}  // namespace fastsim::validation
