// The figures of the agreement report, computed by one code path from the CaseResults of both
// simulators, each with a named tolerance and a verdict.
#pragma once
#include <string>
#include <vector>

#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "validation/case.hpp"

namespace fastsim::validation {

// --- tolerances (what "agrees with SUMO" means) ---
// Travel-time quartiles and discharge also pass within kSamplingZ standard errors of the difference
// (validation/sampling.hpp): a figure of a few vehicles is held to what its sample can carry.
constexpr double kThroughputTolPts = 5.0;       // issue 7: throughput within 5 points
constexpr double kMedianTravelTolRel = 0.15;    // issue 7: median travel time within 15 %
constexpr double kQuartileTravelTolRel = 0.20;  // the quartiles follow queue length more than the median does
constexpr double kDischargeTolRel = 0.10;       // issue 7: bottleneck discharge capacity within 10 %
constexpr double kOutflowTolRel = 0.10;         // outflow per exit: the discharge figure, seen at the exit
constexpr double kMeanSpeedTolRel = 0.15;       // mean speed moves with travel time
constexpr double kTWaitTolRel = 0.25;           // T_wait: averaged over the few vehicles not released ...
constexpr double kTWaitTolAbsS = 30.0;          // ... so small counts get an absolute floor
constexpr double kBacklogTolRel = 0.25;         // insertion backlog at the end of the episode ...
constexpr double kBacklogTolAbsVeh = 10.0;      // ... with a floor of 10 vehicles per episode
constexpr double kBinS = 60.0;                  // detector aggregation interval
constexpr int kMinSaturatedBins = 3;            // fewer saturated intervals: no discharge figure

enum class Verdict { Pass, Fail, NotApplicable };
const char* verdict_name(Verdict v);

struct Figure {
  std::string name;  // e.g. "throughput_pct", "travel_time_median_s[ramp]"
  double fastsim = 0.0, sumo = 0.0;
  std::string tolerance;  // in words, e.g. "|diff| <= 5 pts"
  Verdict verdict = Verdict::NotApplicable;
  std::string note;  // why n/a, or extra context
};

// One input rate of one map: the episodes' trips and both simulators' results, episode by episode.
struct Condition {
  std::string map;
  double demand_vph = 0.0;
  double duration_s = 0.0;
  double step_length_s = 1.0;
  std::vector<std::vector<TripSpec>> trips;
  std::vector<CaseResult> fastsim, sumo;
};

std::vector<Figure> condition_figures(const Map& map, const RouteTable& routes, const Condition& c);

// Detector intervals of one episode, for the speed-flow picture and the discharge figure.
struct DetectorBin {
  std::string bottleneck;
  double start_s = 0.0;
  double flow_vph = 0.0;
  double mean_speed_mps = 0.0;  // of the vehicles crossing in the interval (0 if none)
  bool saturated = false;       // a queue stood upstream during the whole interval
};
std::vector<DetectorBin> detector_bins(const Scenario& sc, const CaseResult& r, double step_length_s,
                                       double duration_s);

// Vehicle-steps per second of stepping only, over a set of results.
double vehicle_steps_per_s(const std::vector<const CaseResult*>& rs);

}  // namespace fastsim::validation
