// The capacity table: breakdowns per rate, free-flow capacity, congested discharge, capacity drop.
#include "validation/capacity.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "sim/common/atomic_file.hpp"
#include "validation/figures.hpp"

namespace fastsim::validation {

double CapacityFigures::drop_pct(int sim) const {
  if (!(free_flow_vph[sim] > 0) || !(discharge_vph[sim] > 0)) return 0.0;
  return 100.0 * (1.0 - discharge_vph[sim] / free_flow_vph[sim]);
}

namespace {

// Detector flows after the map has filled (the first intervals carry the empty map's transient).
constexpr double kCapacityWarmupS = 300.0;
// A breakdown is a queue that persists: a slow driver (speed factor ~0.8) holds up a short queue for a
// minute or so and the merge recovers; a queue standing through three whole intervals has dropped the
// merge to its congested discharge.
constexpr int kBreakdownBins = 3;

struct RateCell {
  int runs = 0, broke[2] = {0, 0};
  double flow_sum[2] = {0, 0};     // mean detector flow after the warm-up, summed over runs
  double passed_flow[2] = {0, 0};  // the same over the runs that did not break down
};

}  // namespace

std::vector<CapacityFigures> write_capacity_report(const std::string& dir, const std::string& command,
                                                   const std::vector<Scenario>& maps,
                                                   const std::vector<CapacityRun>& runs, double step_length_s,
                                                   double duration_s, const std::string& car_follow) {
  std::vector<CapacityFigures> out;
  std::ostringstream md, csv;
  csv << "map,bottleneck,rate_vph,runs,broke_down_fastsim,broke_down_sumo,flow_vph_fastsim,flow_vph_sumo\n";
  md << "# Capacity and capacity drop, fastsim vs SUMO\n\n`" << command << "`\n\n"
     << "Uniform arrivals (one vehicle every 3600 / rate s, random phase, routes by the map's shares), "
     << duration_s << " s per run, step " << step_length_s << " s, " << car_follow
     << ". A run breaks down at a bottleneck when a queue (a vehicle under " << kQueueSpeedMps
     << " m/s on its queue edges) stands through " << kBreakdownBins << " consecutive " << kBinS
     << " s detector intervals. Flow: mean detector flow after " << kCapacityWarmupS
     << " s. Free-flow capacity: the highest mean flow of the runs that did not break down (at any rate; the "
        "breakdown-free rate is the highest rate at which no run broke down); congested discharge: the mean "
        "detector flow over the intervals with a queue, at every rate.\n\n";
  for (size_t m = 0; m < maps.size(); ++m) {
    const Scenario& sc = maps[m];
    for (size_t b = 0; b < sc.bottlenecks.size(); ++b) {
      const std::string& bn = sc.bottlenecks[b].name;
      std::map<double, RateCell> cells;
      std::vector<double> saturated[2];
      for (const CapacityRun& r : runs) {
        if (r.map != static_cast<int>(m)) continue;
        RateCell& cell = cells[r.rate_vph];
        ++cell.runs;
        const CaseResult* res[2] = {r.fastsim, r.sumo};
        for (int s = 0; s < 2; ++s) {
          double flow = 0.0;
          int n = 0, queued_run = 0;
          bool broke = false;
          for (const DetectorBin& bin : detector_bins(sc, *res[s], step_length_s, duration_s)) {
            if (bin.bottleneck != bn) continue;
            queued_run = bin.saturated ? queued_run + 1 : 0;
            broke = broke || queued_run >= kBreakdownBins;
            if (bin.saturated) saturated[s].push_back(bin.flow_vph);
            if (bin.start_s >= kCapacityWarmupS) {
              flow += bin.flow_vph;
              ++n;
            }
          }
          cell.broke[s] += broke ? 1 : 0;
          cell.flow_sum[s] += n > 0 ? flow / n : 0.0;
          if (!broke) cell.passed_flow[s] += n > 0 ? flow / n : 0.0;
        }
      }
      CapacityFigures f;
      f.map = sc.name;
      f.bottleneck = bn;
      md << "## " << sc.name << ": " << bn << "\n\n| rate veh/h | runs | broke down fastsim | SUMO | flow veh/h fastsim "
         << "| SUMO |\n|---|---|---|---|---|---|\n";
      for (const auto& [rate, cell] : cells) {
        char row[256];
        std::snprintf(row, sizeof row, "| %.0f | %d | %d | %d | %.0f | %.0f |\n", rate, cell.runs, cell.broke[0],
                      cell.broke[1], cell.flow_sum[0] / cell.runs, cell.flow_sum[1] / cell.runs);
        md << row;
        csv << sc.name << ',' << bn << ',' << rate << ',' << cell.runs << ',' << cell.broke[0] << ',' << cell.broke[1]
            << ',' << cell.flow_sum[0] / cell.runs << ',' << cell.flow_sum[1] / cell.runs << '\n';
        for (int s = 0; s < 2; ++s) {
          if (cell.broke[s] == 0) f.breakdown_free_rate_vph[s] = std::max(f.breakdown_free_rate_vph[s], rate);
          const int passed = cell.runs - cell.broke[s];
          if (passed > 0) f.free_flow_vph[s] = std::max(f.free_flow_vph[s], cell.passed_flow[s] / passed);
        }
      }
      for (int s = 0; s < 2; ++s) {
        f.saturated_bins[s] = static_cast<int>(saturated[s].size());
        double sum = 0.0;
        for (double x : saturated[s]) sum += x;
        f.discharge_vph[s] = saturated[s].empty() ? 0.0 : sum / saturated[s].size();
      }
      char summary[512];
      std::snprintf(summary, sizeof summary,
                    "\nFree-flow capacity %.0f / %.0f veh/h (fastsim / SUMO; no breakdown in any run up to %.0f / "
                    "%.0f veh/h), congested discharge %.0f / %.0f veh/h (%d / %d saturated intervals), capacity "
                    "drop %.1f / %.1f %%.\n\n",
                    f.free_flow_vph[0], f.free_flow_vph[1], f.breakdown_free_rate_vph[0],
                    f.breakdown_free_rate_vph[1], f.discharge_vph[0], f.discharge_vph[1],
                    f.saturated_bins[0], f.saturated_bins[1], f.drop_pct(0), f.drop_pct(1));
      md << summary;
      out.push_back(f);
    }
  }
  AtomicFile mdf(dir + "/capacity.md");
  mdf.stream() << md.str();
  mdf.commit();
  AtomicFile csvf(dir + "/capacity.csv");
  csvf.stream() << csv.str();
  csvf.commit();
  return out;
}

}  // namespace fastsim::validation
