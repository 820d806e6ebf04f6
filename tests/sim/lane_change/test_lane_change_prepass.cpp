// The lane-change pre-pass computes, for a whole edge at once, what each vehicle would otherwise search
// and integrate itself; the pass uses it while the vehicle's lanes are unchanged. Both must agree exactly.
#include <catch2/catch.hpp>

#include "sim/traffic/episode.hpp"
#include "sim/lane_change/lane_change_prepass.hpp"
#include "sim/lane_change/lane_change_wants.hpp"
#include "sim/step/phases.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

TEST_CASE("pre-pass leaders and anticipated speeds equal the vehicle's own computation", "[property][lane_change]") {
  for (const char* map : {"lane_drop", "on_ramp"}) {
    auto w = test::empty_world(map);
    EpisodeSpec spec;
    spec.demand.demand_vph = *std::max_element(w->sc.demand_levels_vph.begin(), w->sc.demand_levels_vph.end());
    spec.demand.duration_s = 600.0;
    spec.demand.av_share = 0.3;
    spec.seed = 3;
    start_episode(*w, spec);
    long long compared = 0;
    while (w->time_s < spec.demand.duration_s - 1e-9) {
      // The step up to the lane changes, then every multi-lane edge's views against direct computation.
      plan_speeds(*w);
      decide_junctions(*w);
      move_vehicles(*w);
      for (const Edge& edge : w->net.edges) {
        if (edge.internal || edge.lanes.size() < 2) continue;
        prepare_lane_changes(*w, edge);
        for (int l : edge.lanes)
          for (int i : w->lane_vehicles[l]) {
            if (w->arrived[i]) continue;
            const LaneChangeView& view = w->lc_view[i];
            const Neighbour own = own_lane_leader(*w, i);
            REQUIRE(view.own_lead == own.slot);
            REQUIRE(view.own_gap_m == own.gap_m);
            int n[2] = {lc_neighbour(*w, l, -1), lc_neighbour(*w, l, 1)};
            Neighbour lead[2];
            for (int d = 0; d < 2; ++d) {
              if (n[d] < 0) continue;
              lead[d] = leader_ahead(*w, w->route[i], n[d], w->pos_m[i], kNeighbourLookAround_m, i);
              REQUIRE(view.lead[d] == lead[d].slot);
              REQUIRE(view.lead_gap_m[d] == lead[d].gap_m);
            }
            LaneSpeeds speeds[2];
            lane_speeds(*w, i, n, own, lead, speeds);
            for (int d = 0; d < 2; ++d) {
              if (n[d] < 0) continue;
              REQUIRE(view.speeds[d].this_v == speeds[d].this_v);
              REQUIRE(view.speeds[d].neigh_v == speeds[d].neigh_v);
              ++compared;
            }
          }
      }
      change_lanes(*w);
      insert_vehicles(*w);
      remove_arrived(*w);
      advance_clock(*w);
    }
    INFO(map);
    CHECK(compared > 10000);  // the scene had queues on several lanes
  }
}
