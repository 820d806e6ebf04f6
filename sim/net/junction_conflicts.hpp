// Where the paths through a junction meet (SUMO 1.15's MSLink::setRequestInformation): for every link
// and each of its blocking lanes, whether that lane merges into ours, closes the link, crosses it (and
// where), or does not meet it at all. Computed once from the lane shapes when the net is read.
#pragma once
#include <vector>

#include "sim/net/network.hpp"

namespace fastsim {

// Fills Link::conflicts for every link of the network.
void compute_junction_conflicts(Network& net);

// SUMO's PositionVector::intersectsAtLengths2D: the distances along polyline `a` (from its first point)
// at which it meets polyline `b`, in the order found.
std::vector<double> intersections_along(const std::vector<Point>& a, const std::vector<Point>& b);

// SUMO's MSLink::computeDistToDivergence for two internal lanes from the same lane: how far from their
// start they part (come more than `min_dist` apart), as a geometric distance.
double divergence_distance(const Lane& lane, const Lane& sibling, double min_dist);

// Whether `lane` leads directly into `target` through a link that does not yield (a left turn still
// waiting before its internal junction yields to us instead, so it is not followed).
bool merges_into(const Network& net, int lane, int target);

}  // namespace fastsim
