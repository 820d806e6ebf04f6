// Breakdown of a bottleneck: the moment a merge stops flowing and a queue holds at its approach. A
// metered merge that never breaks down carries its breakdown-free capacity; one that does falls back to
// the congested discharge (docs/lane_drop_room.md), so "did it break down, and when" is what tells a
// controller that prevents the breakdown from one that only delays it.
//
// Definition: a bottleneck's approach zone is the last `zone_m` of every lane of its first queue edge
// (the lane drop: all of edge 3, 140 m, before the 4->2 zipper; edge 4's last 200 m before the 2->1
// zipper). After each step the mean speed of the vehicles in the zone is read; the bottleneck breaks
// down at the start of the first run of at least `min_duration_s` in which that mean stays below
// `speed_mps` (an empty zone ends a run: nobody is queued). Flowing zippers slow their vehicles for a
// few seconds; a queue holds them below the threshold for minutes. The zone is that long because the
// 2->1 zipper's queue stands 70-110 m before the merge (vehicles brake for their zipper window there,
// and those that got it accelerate through the last 70 m): a 100 m zone averaged the queue with them
// and missed breakdowns that the FCD shows (docs/lane_drop_room.md).
#pragma once
#include <string>
#include <vector>

#include "sim/net/scenario.hpp"
#include "sim/step/world.hpp"

namespace fastsim {

struct BreakdownParams {
  double zone_m = 200.0;         // approach zone: the last metres of the queue edge's lanes
  double speed_mps = 8.0;        // a queue: the zone's mean speed below this ...
  double min_duration_s = 30.0;  // ... for at least this long
};

// The run-length rule alone, one bottleneck: fed the zone's mean speed after each step.
class BreakdownRule {
 public:
  explicit BreakdownRule(const BreakdownParams& p) : p_(p) {}
  void reset();
  // `step_end_s`: the time at the end of the step of length `dt_s`; `vehicles`: how many were in the zone.
  void observe(double mean_speed_mps, int vehicles, double step_end_s, double dt_s);
  bool broke_down() const { return onset_s_ >= 0.0; }
  double onset_s() const { return onset_s_; }  // start of the first slow run that lasted; -1: never

 private:
  BreakdownParams p_;
  double run_start_s_ = -1.0;  // start of the current slow run, -1: none
  double onset_s_ = -1.0;
};

// One lane of a bottleneck's approach zone: its vehicles at positions >= from_m are in the zone.
struct BreakdownZone {
  int lane;
  double from_m;
};

// The approach zones of a map's bottlenecks (Scenario::bottlenecks' order), each a list of lanes: the
// last `p.zone_m` of every lane of the first queue edge, all of a shorter lane. Lane indices are the
// network's, so a reader of another simulator (SUMO, by lane id) reads the very zones the detector below
// reads. Throws InputError when the scenario has no bottleneck or one has no queue edge.
std::vector<std::vector<BreakdownZone>> breakdown_zones(const Network& net, const Scenario& sc,
                                                        const BreakdownParams& p);

// Which of a map's bottleneck rules broke down first: the earliest onset, the lower index on a tie;
// -1: none did.
int first_breakdown(const std::vector<BreakdownRule>& rules);

// Every bottleneck of a map (Scenario::bottlenecks), read from a world after each step.
class BreakdownDetector {
 public:
  // Throws InputError when the scenario has no bottleneck or one has no queue edge.
  BreakdownDetector(const Network& net, const Scenario& sc, const BreakdownParams& p = {});
  void reset();
  // After each observed stretch of `dt_s` (a step, or a decision interval of several steps).
  void observe(const World& w, double dt_s);
  int bottlenecks() const { return static_cast<int>(rules_.size()); }
  const std::string& name(int b) const { return names_[b]; }
  const BreakdownRule& rule(int b) const { return rules_[b]; }
  double first_onset_s() const;  // the earliest onset of any bottleneck, -1: none broke down
  int first_bottleneck() const;  // which one that was, -1: none
  const std::vector<std::vector<BreakdownZone>>& zones() const { return zones_; }

 private:
  std::vector<std::vector<BreakdownZone>> zones_;  // per bottleneck
  std::vector<BreakdownRule> rules_;
  std::vector<std::string> names_;
};

}  // namespace fastsim
