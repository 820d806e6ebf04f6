// Report writing (every file atomically).
#include "validation/report.hpp"

#include <cstdio>
#include <filesystem>

#include "sim/common/atomic_file.hpp"

namespace fastsim::validation {

namespace {

std::string num(double x) {
  char buf[64];
  const double a = std::fabs(x);
  std::snprintf(buf, sizeof buf, a >= 1000 ? "%.0f" : a >= 10 ? "%.1f" : "%.2f", x);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

Tally tally(const std::vector<ConditionReport>& conditions) {
  Tally t;
  for (const ConditionReport& c : conditions)
    for (const Figure& f : c.figures) {
      if (f.verdict == Verdict::Pass) ++t.pass;
      if (f.verdict == Verdict::Fail) ++t.fail;
      if (f.verdict == Verdict::NotApplicable) ++t.not_applicable;
    }
  return t;
}

void write_report(const std::string& dir, const ReportMeta& meta, const std::vector<ConditionReport>& conditions,
                  const std::vector<SpeedRow>& speed) {
  namespace fs = std::filesystem;
  {
    AtomicFile f((fs::path(dir) / "figures.csv").string());
    f.stream() << "map,demand_vph,figure,fastsim,sumo,tolerance,verdict,note\n";
    for (const ConditionReport& c : conditions)
      for (const Figure& g : c.figures)
        f.stream() << c.map << ',' << c.demand_vph << ',' << csv_field(g.name) << ',' << g.fastsim << ',' << g.sumo
                   << ',' << csv_field(g.tolerance) << ',' << verdict_name(g.verdict) << ',' << csv_field(g.note)
                   << '\n';
    f.commit();
  }
  {
    AtomicFile f((fs::path(dir) / "detector.csv").string());
    f.stream() << "map,demand_vph,simulator,bottleneck,start_s,flow_vph,mean_speed_mps,saturated\n";
    for (const ConditionReport& c : conditions)
      for (int side = 0; side < 2; ++side)
        for (const DetectorBin& b : side ? c.sumo_bins : c.fastsim_bins)
          f.stream() << c.map << ',' << c.demand_vph << ',' << (side ? "sumo" : "fastsim") << ','
                     << csv_field(b.bottleneck) << ',' << b.start_s << ',' << b.flow_vph << ',' << b.mean_speed_mps
                     << ',' << (b.saturated ? 1 : 0) << '\n';
    f.commit();
  }
  {
    AtomicFile f((fs::path(dir) / "speed.csv").string());
    f.stream() << "map,fastsim_vehicle_steps_per_s,sumo_vehicle_steps_per_s,ratio\n";
    for (const SpeedRow& s : speed)
      f.stream() << s.map << ',' << s.fastsim_vps << ',' << s.sumo_vps << ','
                 << (s.sumo_vps > 0 ? s.fastsim_vps / s.sumo_vps : 0.0) << '\n';
    f.commit();
  }
  AtomicFile f((fs::path(dir) / "report.md").string());
  std::ostream& o = f.stream();
  const Tally t = tally(conditions);
  o << "# fastsim vs SUMO: agreement report\n\n"
    << "Command: `" << meta.command << "`  \n"
    << "SUMO: " << meta.sumo_version << "; car following: " << meta.car_follow << "; step " << meta.step_length_s
    << " s; " << meta.episodes << " evaluation episode(s) of " << meta.duration_s << " s per input rate; HVs only; "
    << "teleports off in SUMO (fastsim does not model them); a collision is an overlap in both.\n\n"
    << "**" << t.pass << " PASS, " << t.fail << " FAIL, " << t.not_applicable << " n/a.** "
    << "Travel times count from the scheduled entry (waiting at the entry included); outflow after the "
       "warm-up; discharge = mean detector flow over 60 s intervals with a queue (a vehicle under "
    << kQueueSpeedMps << " m/s) upstream of the bottleneck during the whole interval.\n\n";
  std::string map;
  for (const ConditionReport& c : conditions) {
    if (c.map != map) {
      map = c.map;
      o << "## " << map << "\n\n";
      if (meta.plots.empty())
        o << "![throughput](" << map << "_throughput.png) ![speed-flow](" << map << "_speed_flow.png)\n\n";
    }
    o << "### " << num(c.demand_vph) << " veh/h\n\n| figure | fastsim | SUMO | tolerance | verdict | note |\n"
      << "|---|---:|---:|---|---|---|\n";
    for (const Figure& g : c.figures)
      o << "| " << g.name << " | " << num(g.fastsim) << " | " << num(g.sumo) << " | " << g.tolerance << " | "
        << (g.verdict == Verdict::Fail ? "**FAIL**" : verdict_name(g.verdict)) << " | " << g.note << " |\n";
    o << "\n";
  }
  o << "## Speed\n\nVehicle-steps per second of stepping alone (no observation), each simulator in " << meta.jobs
    << " process(es)/thread(s) at once on the same machine, same scenarios.\n\n"
    << "| map | fastsim | SUMO (libsumo) | ratio |\n|---|---:|---:|---:|\n";
  for (const SpeedRow& s : speed)
    o << "| " << s.map << " | " << num(s.fastsim_vps) << " | " << num(s.sumo_vps) << " | "
      << num(s.sumo_vps > 0 ? s.fastsim_vps / s.sumo_vps : 0.0) << "x |\n";
  if (!meta.plots.empty()) o << "\nPlots: " << meta.plots << "\n";
  f.commit();
}

}  // namespace fastsim::validation
