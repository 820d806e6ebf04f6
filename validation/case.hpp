// One validation case (a map, an input rate, one evaluation episode, one simulator) and what a run of it
// leaves: the trip records, the step counters, the bottleneck observations, the first breakdown and the
// stepping time. Both simulators fill the same CaseResult, so that every figure is computed by the same
// code from it.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "control/alinea.hpp"
#include "control/stagger.hpp"
#include "sim/metrics/breakdown.hpp"
#include "sim/step/world.hpp"

namespace fastsim::validation {

// Speed under which a vehicle counts as queued when deciding whether a bottleneck is saturated.
constexpr double kQueueSpeedMps = 2.0;

struct CaseSpec {
  std::string map;
  std::string maps_dir;
  std::string car_follow = "krauss";
  double demand_vph = 0.0;
  int episode = 0;
  double duration_s = 1200.0;
  double step_length_s = 1.0;
  uint64_t seed = 1;
  uint64_t sumo_seed = 1;  // SUMO's own random seed (its dawdling): --sumo-seed, by default the episode set's
  // "episode": evaluation episode `episode` of the rate (SPEC 4); "uniform": evenly spaced arrivals at
  // the rate, random stream `episode` (the capacity measurement).
  std::string arrivals = "episode";
  // "nc", or "alinea": the same ALINEA law meters the map's meter light in both simulators, from their
  // own detector readings; or "stagger": the same staggered meter (control/stagger.hpp) in both, from
  // their own detectors, queues and speeds; or "policy": a trained policy (checkpoint) drives the
  // activated AVs in both, from the state tensors each builds from its own vehicles.
  std::string controller = "nc";
  std::string checkpoint;        // policy: its policy.bin / checkpoint.bin
  double av_share = 0.0;         // of the episode's vehicles (the policy's in policy comparisons)
  bool conservative_avs = false;
  int trace_decisions = 0;  // policy: both sides write their first decisions' state tensors (tensor_trace_path)
  double sigma = -1.0;      // Krauss dawdling of every type in both simulators; < 0: the types' own
  // Both sides write their trajectories as FCD (cases/*.fastsim.fcd.xml, *.sumo.fcd.xml) and SUMO its
  // link approaches (*.sumo.links.xml: every vehicle's announced arrival and leave per junction link).
  bool trajectories = false;
  control::AlineaParams alinea;
  std::string alinea_detector_edge;  // empty: the map's
  double alinea_detector_pos_m = -1.0;
  control::StaggerParams stagger;  // "stagger": its cycle's rate law is `alinea` (stagger.rate is ignored)
  BreakdownParams breakdown;       // the breakdown rule both sides apply to their own vehicles
  std::string rou_file;  // the episode as SUMO routes (written by the parent)
  std::string result_file;
};

// Observations of one bottleneck, per step.
struct BottleneckTrace {
  std::vector<double> crossing_time_s;  // end of the step in which a vehicle first reached the detector
  std::vector<double> crossing_speed_mps;
  std::vector<uint8_t> queued;  // per step: a queue stood on the queue edges at the end of the step
};

// The first breakdown of a case (sim/metrics/breakdown.hpp's rule, fed after every step).
struct CaseBreakdown {
  int bottleneck = -1;    // which broke down first (Scenario::bottlenecks' index), -1: none
  double onset_s = -1.0;  // when, -1: none
  bool broke_down() const { return bottleneck >= 0; }
};

struct CaseResult {
  std::vector<double> inserted_s;  // per trip, -1 = never
  std::vector<double> exit_s;      // per trip, -1 = never
  StepStats stats;                 // collisions, teleports, vehicle-steps, speed sum
  std::vector<BottleneckTrace> bottlenecks;
  CaseBreakdown breakdown;
  double step_wall_s = 0.0;  // wall time spent stepping the simulator only
  std::array<long long, 6> action_counts{};  // policy: the activated AVs' decisions per action (rl's order)
  std::string simulator;     // "fastsim" | "sumo"
  std::string version;       // of the simulator
};

// Where a side ("fastsim" or "sumo") writes the tensors of a case's first decisions.
std::string tensor_trace_path(const CaseSpec& c, const std::string& simulator);

// ALINEA's cycles (end time, measured occupancy, next rate and cycle) as CSV beside the case's routes
// (cases/*.fastsim.alinea.csv and *.sumo.alinea.csv), to compare the loop in both simulators.
void write_alinea_trace(const CaseSpec& c, const std::string& simulator, const control::Alinea& alinea);

// The staggered meter's light, per step: what it showed during the step that started at time_s, and
// the cycle that step ran under (the guard's or ALINEA's).
struct StaggerStep {
  double time_s = 0.0;
  std::string state;
  bool guarding = false;
  double cycle_s = 0.0;
};
// As CSV beside the case's routes (cases/*.fastsim.stagger.csv and *.sumo.stagger.csv), to compare the
// meter in both simulators step by step.
void write_stagger_trace(const CaseSpec& c, const std::string& simulator, const std::vector<StaggerStep>& steps);
// The staggered meter's parameters of a case: c.stagger with its rate c.alinea.
control::StaggerParams case_stagger_params(const CaseSpec& c);

void write_case_spec(const std::string& path, const CaseSpec& c);
CaseSpec read_case_spec(const std::string& path);
void write_case_result(const std::string& path, const CaseResult& r);  // atomic
CaseResult read_case_result(const std::string& path);                  // InputError naming the file

// Bottleneck observation shared by both simulators: the caller reports every vehicle on the road after
// each step (its normal or internal edge, position along the lane, speed); crossings are counted once
// per vehicle, at the first step it is on the detector edge at or beyond the detector position.
class BottleneckObserver {
 public:
  BottleneckObserver(const std::vector<Bottleneck>& bns, int max_vehicle_ids);
  void begin_step();
  void vehicle(int vehicle_id, int edge, double pos_m, double speed_mps);
  void end_step(double time_s);
  std::vector<BottleneckTrace> take();

 private:
  const std::vector<Bottleneck>& bns_;
  std::vector<BottleneckTrace> traces_;
  std::vector<std::vector<uint8_t>> counted_;  // [bottleneck][vehicle id]
  std::vector<uint8_t> queued_now_;
  std::vector<std::vector<double>> crossed_now_;  // [bottleneck] speeds of this step's crossings
};

}  // namespace fastsim::validation
