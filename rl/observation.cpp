// State tensors from the vehicle table (SPEC §5).
#include "rl/observation.hpp"

#include <algorithm>
#include <cmath>

namespace fastsim::rl {

int lane_action_target(const Network& net, const RouteTable& routes, int lane, int route, int dir) {
  const Lane& l = net.lanes[lane];
  if (l.internal) return -1;
  const int target = dir > 0 ? l.left : l.right;
  if (target < 0) return -1;
  const bool keeps = routes.keeps_route(route, lane, target);
  const int best = routes.best_lane(route, lane);
  const bool towards_best =
      best >= 0 && (net.lanes[best].index - l.index) * dir > 0 && routes.serves_further(route, best, lane);
  return keeps || towards_best ? target : -1;
}

bool action_allowed(const Network& net, const RouteTable& routes, int lane, int route, int action) {
  if (action == kActionLeft) return lane_action_target(net, routes, lane, route, +1) >= 0;
  if (action == kActionRight) return lane_action_target(net, routes, lane, route, -1) >= 0;
  return action >= kFirstSpeedAction && action < kActions;
}

void build_observation(const RlMap& map, const RouteTable& routes, const VehicleView* vehicles, int n,
                       double obs_range_m, const ObsView& out, Point* xy) {
  const RlScenario& sc = map.rl;
  const int c_max = sc.max_vehicles_C, n_max = sc.max_avs_N;
  std::fill(out.state_mask, out.state_mask + c_max, 0.0f);
  std::fill(out.features, out.features + c_max * kFeatures, 0.0f);
  std::fill(out.av_mask, out.av_mask + n_max, 0.0f);
  std::fill(out.av_row, out.av_row + n_max, -1);
  std::fill(out.obs_mask, out.obs_mask + n_max * c_max, 0.0f);
  std::fill(out.action_mask, out.action_mask + n_max * kActions, 0.0f);
  const double sx = 1.0 / (sc.box_max_x - sc.box_min_x), sy = 1.0 / (sc.box_max_y - sc.box_min_y);
  const int rows = std::min(n, c_max);
  for (int row = 0; row < rows; ++row) {
    const VehicleView& v = vehicles[row];
    double heading = 0.0;
    const Point p = map.net.position_at(v.lane, v.pos_m, &heading);
    xy[row] = p;
    float* f = out.features + row * kFeatures;
    f[0] = static_cast<float>((p.x - sc.box_min_x) * sx);
    f[1] = static_cast<float>((p.y - sc.box_min_y) * sy);
    f[2] = static_cast<float>(std::sin(heading));
    f[3] = static_cast<float>(std::cos(heading));
    f[4] = static_cast<float>(v.speed_mps / map.net.lanes[v.lane].speed_mps);
    f[5] = static_cast<float>(v.turn_signal);
    f[6] = !v.is_av ? -1.0f : (v.av_slot >= 0 ? 1.0f : 0.0f);
    f[7] = v.is_av ? static_cast<float>(v.av_age_s / kTravelTimeScale_s) : -1.0f;
    out.state_mask[row] = 1.0f;
    if (v.av_slot >= 0) {
      out.av_row[v.av_slot] = row;
      out.av_mask[v.av_slot] = 1.0f;
      float* am = out.action_mask + v.av_slot * kActions;
      for (int a = 0; a < kActions; ++a) am[a] = action_allowed(map.net, routes, v.lane, v.route, a) ? 1.0f : 0.0f;
    }
  }
  const double r2 = obs_range_m * obs_range_m;
  for (int s = 0; s < n_max; ++s) {
    const int me = out.av_row[s];
    if (me < 0) continue;
    float* om = out.obs_mask + s * c_max;
    for (int j = 0; j < rows; ++j) {
      const double dx = xy[j].x - xy[me].x, dy = xy[j].y - xy[me].y;
      om[j] = dx * dx + dy * dy <= r2 ? 1.0f : 0.0f;
    }
    om[me] = 1.0f;  // every AV sees itself
  }
}

}  // namespace fastsim::rl
