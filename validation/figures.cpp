// Figure computation: metrics of §8 through the simulator's own MetricsAccumulator (fed with the trip
// records of either simulator), plus per-route travel times, outflow per exit, backlog and the
// bottleneck discharge from the detector traces.
#include "validation/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "sim/metrics/metrics.hpp"
#include "validation/sampling.hpp"

namespace fastsim::validation {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Pass:
      return "PASS";
    case Verdict::Fail:
      return "FAIL";
    default:
      return "n/a";
  }
}

namespace {

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

Figure absolute(const std::string& name, double f, double s, double tol, const char* unit) {
  Figure g{name, f, s, "abs diff <= " + fmt("%g", tol) + " " + unit, Verdict::Pass, ""};
  if (std::fabs(f - s) > tol + 1e-9) g.verdict = Verdict::Fail;
  return g;
}

// Relative to SUMO, with an optional absolute floor for small values.
Figure relative(const std::string& name, double f, double s, double tol_rel, double floor_abs = 0.0,
                const char* unit = "") {
  std::string tol = "abs diff <= " + fmt("%g", tol_rel * 100) + " % of SUMO";
  if (floor_abs > 0) tol += " or " + fmt("%.4g", floor_abs) + " " + unit;
  Figure g{name, f, s, tol, Verdict::Pass, ""};
  if (std::fabs(f - s) > std::max(tol_rel * std::fabs(s), floor_abs) + 1e-9) g.verdict = Verdict::Fail;
  return g;
}

// Relative to SUMO, or within kSamplingZ standard errors of the difference (sampling_se: the paired
// episode bootstrap's) when the figure rests on so few vehicles that another episode draw moves it more.
Figure relative_or_sampling(const std::string& name, double f, double s, double tol_rel, double sampling_se,
                            const char* unit, const std::string& sample) {
  Figure g = relative(name, f, s, tol_rel, kSamplingZ * sampling_se, unit);
  g.note = sample;
  if (sampling_se > 0)
    g.note = "the floor is " + fmt("%g", kSamplingZ) + " standard errors of the difference (paired bootstrap over " +
             "episodes); " + sample;
  return g;
}

Figure zero_in_both(const std::string& name, double f, double s) {
  return {name, f, s, "must be 0 in both", f == 0 && s == 0 ? Verdict::Pass : Verdict::Fail, ""};
}

// Everything one simulator's episodes of a condition give.
struct Side {
  Metrics m;
  std::map<std::string, PerEpisode> travel_by_route;            // released vehicles, per episode
  std::map<std::string, double> outflow_by_exit_vph;           // mean over episodes
  double backlog_veh = 0.0;                                    // waiting at the entries at the end, per episode
  double insertion_delay_s = 0.0;                              // mean over inserted vehicles
  std::map<std::string, PerEpisode> saturated_flows;           // per bottleneck, saturated bins per episode
};

Side summarise(const Map& map, const RouteTable& routes, const Condition& c, const std::vector<CaseResult>& rs) {
  const Scenario& sc = map.scenario;
  Side side;
  MetricsAccumulator acc;
  const double warmup = outflow_warmup_s(c.duration_s);
  for (const Route& r : sc.routes) side.travel_by_route[r.id].assign(rs.size(), {});
  for (const Bottleneck& b : sc.bottlenecks) side.saturated_flows[b.name].assign(rs.size(), {});
  long long inserted = 0;
  double delay_sum = 0.0;
  for (size_t e = 0; e < rs.size(); ++e) {
    TripRecords rec{c.trips[e], rs[e].inserted_s, rs[e].exit_s};
    acc.add(map.net, sc, routes, rec, rs[e].stats, c.duration_s);
    std::map<std::string, long long> exits;
    for (const Route& r : sc.routes) exits[map.net.edges[r.edges.back()].id] += 0;
    for (size_t t = 0; t < rec.spec.size(); ++t) {
      const TripSpec& s = rec.spec[t];
      if (s.scheduled_s > c.duration_s) continue;
      const Route& route = sc.routes[s.route];
      if (rec.inserted_s[t] >= 0) {
        ++inserted;
        delay_sum += rec.inserted_s[t] - s.scheduled_s;
      } else {
        side.backlog_veh += 1.0;
      }
      if (rec.exit_s[t] >= 0 && rec.exit_s[t] <= c.duration_s + 1e-9) {
        side.travel_by_route[route.id][e].push_back(rec.exit_s[t] - s.scheduled_s);
        if (rec.exit_s[t] > warmup) ++exits[map.net.edges[route.edges.back()].id];
      }
    }
    for (const auto& [exit, n] : exits)
      side.outflow_by_exit_vph[exit] += n * 3600.0 / (c.duration_s - warmup) / static_cast<double>(rs.size());
    for (const DetectorBin& b : detector_bins(sc, rs[e], c.step_length_s, c.duration_s))
      if (b.saturated) side.saturated_flows[b.bottleneck][e].push_back(b.flow_vph);
  }
  side.m = acc.result();
  side.backlog_veh /= std::max<size_t>(1, rs.size());
  side.insertion_delay_s = inserted > 0 ? delay_sum / inserted : 0.0;
  return side;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

std::vector<double> pooled(const PerEpisode& per_episode) {
  std::vector<double> all;
  for (const auto& v : per_episode) all.insert(all.end(), v.begin(), v.end());
  return all;
}

const PerEpisode& of(const std::map<std::string, PerEpisode>& m, const std::string& key) {
  static const PerEpisode none;
  return m.count(key) ? m.at(key) : none;
}

std::string sample_sizes(const char* what, size_t f, size_t s) {
  return std::to_string(f) + " / " + std::to_string(s) + " " + what + " (fastsim / SUMO)";
}

}  // namespace

std::vector<DetectorBin> detector_bins(const Scenario& sc, const CaseResult& r, double step_length_s,
                                       double duration_s) {
  std::vector<DetectorBin> bins;
  const int nbins = static_cast<int>(std::floor(duration_s / kBinS + 1e-9));
  const int steps_per_bin = static_cast<int>(std::lround(kBinS / step_length_s));
  for (size_t b = 0; b < r.bottlenecks.size() && b < sc.bottlenecks.size(); ++b) {
    const BottleneckTrace& tr = r.bottlenecks[b];
    std::vector<int> count(nbins, 0);
    std::vector<double> speed(nbins, 0.0);
    for (size_t k = 0; k < tr.crossing_time_s.size(); ++k) {
      // A crossing at the end of step (t - dt, t] belongs to the interval holding t - dt.
      const int i = static_cast<int>(std::floor((tr.crossing_time_s[k] - step_length_s) / kBinS + 1e-9));
      if (i < 0 || i >= nbins) continue;
      ++count[i];
      speed[i] += tr.crossing_speed_mps[k];
    }
    for (int i = 0; i < nbins; ++i) {
      DetectorBin d;
      d.bottleneck = sc.bottlenecks[b].name;
      d.start_s = i * kBinS;
      d.flow_vph = count[i] * 3600.0 / kBinS;
      d.mean_speed_mps = count[i] > 0 ? speed[i] / count[i] : 0.0;
      d.saturated = true;
      for (int s = i * steps_per_bin; s < (i + 1) * steps_per_bin; ++s)
        if (s >= static_cast<int>(tr.queued.size()) || !tr.queued[s]) d.saturated = false;
      bins.push_back(d);
    }
  }
  return bins;
}

std::vector<Figure> condition_figures(const Map& map, const RouteTable& routes, const Condition& c) {
  const Side f = summarise(map, routes, c, c.fastsim);
  const Side s = summarise(map, routes, c, c.sumo);
  std::vector<Figure> out;
  out.push_back(absolute("throughput_pct", f.m.throughput_pct, s.m.throughput_pct, kThroughputTolPts, "pts"));
  for (const auto& [exit, v] : s.outflow_by_exit_vph)
    out.push_back(relative("outflow_vph[" + exit + "]",
                           f.outflow_by_exit_vph.count(exit) ? f.outflow_by_exit_vph.at(exit) : 0.0, v,
                           kOutflowTolRel));
  for (const Route& r : map.scenario.routes) {
    const PerEpisode &ef = of(f.travel_by_route, r.id), &es = of(s.travel_by_route, r.id);
    const Quartiles qf = quartiles(pooled(ef)), qs = quartiles(pooled(es));
    std::vector<double> se = paired_bootstrap_se(ef, es, [](std::vector<double>& v) {
      const Quartiles q = quartiles(std::move(v));
      return std::vector<double>{q.median, q.q25, q.q75};
    });
    se.resize(3, 0.0);
    const std::string n = sample_sizes("released vehicles", qf.count, qs.count);
    out.push_back(relative_or_sampling("travel_time_median_s[" + r.id + "]", qf.median, qs.median,
                                       kMedianTravelTolRel, se[0], "s", n));
    out.push_back(
        relative_or_sampling("travel_time_q25_s[" + r.id + "]", qf.q25, qs.q25, kQuartileTravelTolRel, se[1], "s", n));
    out.push_back(
        relative_or_sampling("travel_time_q75_s[" + r.id + "]", qf.q75, qs.q75, kQuartileTravelTolRel, se[2], "s", n));
  }
  out.push_back(relative("t_wait_s", f.m.t_wait_s, s.m.t_wait_s, kTWaitTolRel, kTWaitTolAbsS, "s"));
  out.push_back(
      relative("insertion_backlog_veh", f.backlog_veh, s.backlog_veh, kBacklogTolRel, kBacklogTolAbsVeh, "veh"));
  {
    Figure d{"insertion_delay_s", f.insertion_delay_s,    s.insertion_delay_s,
             "reported only",     Verdict::NotApplicable, "mean over inserted vehicles"};
    out.push_back(d);
  }
  out.push_back(relative("mean_speed_mps", f.m.mean_speed_mps, s.m.mean_speed_mps, kMeanSpeedTolRel));
  for (const Bottleneck& b : map.scenario.bottlenecks) {
    const PerEpisode &ef = of(f.saturated_flows, b.name), &es = of(s.saturated_flows, b.name);
    const std::vector<double> ff = pooled(ef), sf = pooled(es);
    std::vector<double> se =
        paired_bootstrap_se(ef, es, [](std::vector<double>& v) { return std::vector<double>{mean(v)}; });
    se.resize(1, 0.0);
    Figure g = relative_or_sampling("discharge_vph[" + b.name + "]", mean(ff), mean(sf), kDischargeTolRel, se[0],
                                    "veh/h", sample_sizes("saturated 60 s intervals", ff.size(), sf.size()));
    g.note = "mean detector flow; " + g.note;
    if (static_cast<int>(ff.size()) < kMinSaturatedBins || static_cast<int>(sf.size()) < kMinSaturatedBins) {
      g.verdict = Verdict::NotApplicable;
      g.note += "; fewer than " + std::to_string(kMinSaturatedBins) + " in one of them: not saturated";
    }
    out.push_back(g);
  }
  out.push_back(zero_in_both("collisions", static_cast<double>(f.m.collisions), static_cast<double>(s.m.collisions)));
  return out;
}

double vehicle_steps_per_s(const std::vector<const CaseResult*>& rs) {
  double steps = 0, wall = 0;
  for (const CaseResult* r : rs) {
    steps += static_cast<double>(r->stats.vehicle_steps);
    wall += r->step_wall_s;
  }
  return wall > 0 ? steps / wall : 0.0;
}

}  // namespace fastsim::validation
