// Route navigation precomputed per (route, lane): the next lane a vehicle on that route enters, and how
// far it can drive from the lane's start without changing lanes. Immutable, shared by all worlds.
#pragma once
#include <vector>

#include "sim/net/network.hpp"
#include "sim/net/scenario.hpp"

namespace fastsim {

constexpr int kRouteExit = -2;               // the lane is on the route's last edge: the vehicle leaves at its end
constexpr int kRouteDeadEnd = -1;            // no link continues the route: the vehicle must change lanes first
constexpr int kOffRoute = -3;                // the lane's edge is not on the route
constexpr double kExitContinuation_m = 1e6;  // continuation credited beyond a route's exit
constexpr double kSameContinuation_m = 0.5;  // lanes whose continuations differ by less serve a route equally

struct RouteStep {
  int next_lane = kOffRoute;
  int link = -1;  // the link used to reach next_lane
};

struct RouteTable {
  int num_lanes = 0;
  std::vector<RouteStep> steps;        // [route * num_lanes + lane]
  std::vector<double> continuation_m;  // [route * num_lanes + lane]; < 0 off route
  std::vector<int> best_lane_of;       // [route * num_lanes + lane]: best_lane() of the lane's edge

  const RouteStep& step(int route, int lane) const { return steps[route * num_lanes + lane]; }
  double continuation(int route, int lane) const { return continuation_m[route * num_lanes + lane]; }
  // SUMO's bestLanes length: from the lane's start to where it stops serving the route (its dead end or
  // the route's end; nothing is credited beyond the exit). Lane-change rules compare it with distances.
  double best_lanes_length(int route, int lane) const {
    const double c = continuation(route, lane);
    return c >= kExitContinuation_m ? c - kExitContinuation_m : c;
  }
  // On a normal edge: the lane of `edge` with the longest continuation nearest to `from_lane`.
  int best_lane(const Network& net, int route, int edge, int from_lane) const;
  int best_lane(int route, int lane) const { return best_lane_of[route * num_lanes + lane]; }
  // The route rules of lane changes, shared by the simulator's LC2013 and the env's lane actions: a
  // change from `from` to `target` keeps the route (the target serves it at least as far, within
  // kSameContinuation_m), and lane `better` serves the route clearly further than lane `l`.
  bool keeps_route(int route, int from, int target) const {
    return continuation(route, target) >= continuation(route, from) - kSameContinuation_m;
  }
  bool serves_further(int route, int better, int l) const {
    return continuation(route, better) > continuation(route, l) + kSameContinuation_m;
  }
};

RouteTable build_route_table(const Network& net, const Scenario& sc);

}  // namespace fastsim
