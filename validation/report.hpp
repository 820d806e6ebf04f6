// The agreement report in DIR: report.md (tables with PASS/FAIL per figure), figures.csv, detector.csv
// (the speed-flow picture's data), speed.csv, and the plots drawn from them by plot_validation.py.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "validation/figures.hpp"

namespace fastsim::validation {

struct ConditionReport {
  std::string map;
  double demand_vph = 0.0;
  std::vector<Figure> figures;
  std::vector<DetectorBin> fastsim_bins, sumo_bins;  // every episode's intervals
  std::array<long long, 6> fastsim_actions{}, sumo_actions{};  // a policy's decisions per action, all episodes
};

struct SpeedRow {
  std::string map;
  double fastsim_vps = 0.0, sumo_vps = 0.0;  // vehicle-steps per second, stepping only, one process each
};

struct ReportMeta {
  std::string command;
  std::string sumo_version;
  std::string car_follow;
  double step_length_s = 1.0;
  double duration_s = 0.0;
  int episodes = 0;
  int jobs = 1;
  std::string plots;  // how the plots went: "" = drawn, else why not
};

void write_report(const std::string& dir, const ReportMeta& meta, const std::vector<ConditionReport>& conditions,
                  const std::vector<SpeedRow>& speed);

// Counts over the report's figures.
struct Tally {
  int pass = 0, fail = 0, not_applicable = 0;
};
Tally tally(const std::vector<ConditionReport>& conditions);

}  // namespace fastsim::validation
