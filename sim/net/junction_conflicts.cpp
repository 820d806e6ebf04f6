// Crossing points of internal lanes after SUMO 1.15's MSLink::setRequestInformation: the last
// intersection of the two lane shapes, moved back by half the other lane's width, in lane length.
#include "sim/net/junction_conflicts.hpp"

#include <algorithm>
#include <cmath>

namespace fastsim {
namespace {

// The normal lane a lane leads to (itself when normal).
int lane_target(const Network& net, int lane) {
  return net.lanes[lane].internal ? net.links[net.lanes[lane].entered_by_link].target_lane : lane;
}

// A geometric distance along a lane's shape as a distance along the lane (SUMO's
// interpolateGeometryPosToLanePos: shapes and lengths may differ).
double geometry_to_lane_pos(const Lane& lane, double geo_m) {
  const double geo_len = lane.shape_offset_m.empty() ? 0.0 : lane.shape_offset_m.back();
  return geo_len > 0.0 ? geo_m * lane.length_m / geo_len : geo_m;
}

// The crossing point on `own` of a foe lane `foe`, as SUMO computes it: the last intersection along
// `own`, less half the foe's width, not below 0. Negative when the shapes do not meet.
double crossing_point(const Lane& own, const Lane& foe) {
  std::vector<double> at = intersections_along(own.shape, foe.shape);
  if (at.empty()) return -1.0;
  const double last = *std::max_element(at.begin(), at.end());
  return geometry_to_lane_pos(own, std::max(0.0, last - foe.width_m / 2.0));
}

double dist2d(const Point& a, const Point& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Distance from p to the polyline (its nearest point, ends included).
double distance_to_polyline(const Point& p, const std::vector<Point>& line) {
  double best = line.empty() ? 0.0 : dist2d(p, line.front());
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const double dx = line[i + 1].x - line[i].x, dy = line[i + 1].y - line[i].y;
    const double len2 = dx * dx + dy * dy;
    const double t = len2 > 0.0 ? std::clamp(((p.x - line[i].x) * dx + (p.y - line[i].y) * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, dist2d(p, {line[i].x + t * dx, line[i].y + t * dy}));
  }
  return best;
}

// From the end of `line` backwards, the length over which its points stay more than min_dist from the
// other lane (`dist[k]`: point k's distance to it), interpolating the segment where it comes closer.
double length_behind_divergence(const std::vector<Point>& line, const std::vector<double>& dist, double min_dist) {
  double lbc = 0.0;
  for (int k = static_cast<int>(line.size()) - 2; k >= 0; --k) {
    const double seg = dist2d(line[k], line[k + 1]);
    if (dist[k] > min_dist) {
      lbc += seg;
    } else {
      lbc += seg - (min_dist - dist[k]) * seg / (dist[k + 1] - dist[k]);
      break;
    }
  }
  return lbc;
}

// Where `lane` starts to overlap `other` before they merge: from the lane's start, the first point of
// the stretch at its end over which its centre line stays within min_dist of the other's (interpolated
// like length_behind_divergence). The lane's end when even its end is farther.
double merge_zone_start(const Lane& lane, const Lane& other, double min_dist) {
  const std::vector<Point>& l = lane.shape;
  if (l.size() < 2 || other.shape.size() < 2) return lane.length_m;
  std::vector<double> d(l.size());
  for (size_t k = 0; k < l.size(); ++k) d[k] = distance_to_polyline(l[k], other.shape);
  if (d.back() > min_dist) return lane.length_m;
  double inside = 0.0;  // geometric length at the end within min_dist
  for (int k = static_cast<int>(l.size()) - 2; k >= 0; --k) {
    const double seg = dist2d(l[k], l[k + 1]);
    if (d[k] <= min_dist) {
      inside += seg;
    } else {
      inside += (min_dist - d[k + 1]) * seg / (d[k] - d[k + 1]);
      break;
    }
  }
  return geometry_to_lane_pos(lane, std::max(0.0, lane.shape_offset_m.back() - inside));
}

}  // namespace

double divergence_distance(const Lane& lane, const Lane& sibling, double min_dist) {
  const std::vector<Point>&l = lane.shape, &s = sibling.shape;
  const double length = l.empty() ? 0.0 : lane.shape_offset_m.back();
  const double sib_length = s.empty() ? 0.0 : sibling.shape_offset_m.back();
  double lbc_lane = 0.0, lbc_sibling = 0.0;
  if (l.size() >= 2 && s.size() >= 2 && dist2d(l.back(), s.back()) > min_dist) {
    std::vector<double> dl(l.size()), ds(s.size());
    for (size_t k = 0; k < l.size(); ++k) dl[k] = distance_to_polyline(l[k], s);
    for (size_t k = 0; k < s.size(); ++k) ds[k] = distance_to_polyline(s[k], l);
    if (ds.back() > min_dist && dl.back() > min_dist) {
      lbc_sibling = length_behind_divergence(s, ds, min_dist);
      lbc_lane = length_behind_divergence(l, dl, min_dist);
    }
  }
  const double d1 = sibling.length_m - lbc_sibling, d2 = lane.length_m - lbc_lane;
  return std::min({std::max(d1, d2), sib_length, length});
}

std::vector<double> intersections_along(const std::vector<Point>& a, const std::vector<Point>& b) {
  std::vector<double> out;
  double along = 0.0;
  for (size_t i = 0; i + 1 < a.size(); ++i) {
    const double ax = a[i + 1].x - a[i].x, ay = a[i + 1].y - a[i].y;
    const double seg = std::hypot(ax, ay);
    for (size_t j = 0; j + 1 < b.size(); ++j) {
      const double bx = b[j + 1].x - b[j].x, by = b[j + 1].y - b[j].y;
      const double denom = ax * by - ay * bx;
      if (std::fabs(denom) < 1e-12) continue;  // parallel segments do not cross
      const double cx = b[j].x - a[i].x, cy = b[j].y - a[i].y;
      const double t = (cx * by - cy * bx) / denom;  // along a's segment
      const double u = (cx * ay - cy * ax) / denom;  // along b's segment
      constexpr double kEps = 1e-9;
      if (t < -kEps || t > 1.0 + kEps || u < -kEps || u > 1.0 + kEps) continue;
      out.push_back(along + std::clamp(t, 0.0, 1.0) * seg);
    }
    along += seg;
  }
  return out;
}

bool merges_into(const Network& net, int lane, int target) {
  const Lane& l = net.lanes[lane];
  if (l.links.empty() || net.links[l.links.front()].state == LinkState::Minor) return false;
  return lane_target(net, lane) == target;
}

void compute_junction_conflicts(Network& net) {
  constexpr double kDivergenceMinWidth_m = 2.5;  // SUMO's DIVERGENCE_MIN_WIDTH
  for (Link& link : net.links) {
    link.siblings.clear();
    const Lane& own = net.lanes[link.next_lane];
    if (!net.lanes[link.from_lane].internal && own.internal)
      for (int other : net.lanes[link.from_lane].links) {
        const Lane& sib = net.lanes[net.links[other].next_lane];
        if (&sib == &own || !sib.internal || own.shape.empty() || sib.shape.empty()) continue;
        const double min_dist = std::min(kDivergenceMinWidth_m, 0.5 * (own.width_m + sib.width_m));
        if (dist2d(own.shape.front(), sib.shape.front()) >= min_dist) continue;  // laterally apart from the start
        Sibling sb;
        sb.lane = net.links[other].next_lane;
        sb.own_m = std::min(own.length_m, geometry_to_lane_pos(own, divergence_distance(own, sib, min_dist)));
        sb.foe_m = std::min(sib.length_m, geometry_to_lane_pos(sib, divergence_distance(sib, own, min_dist)));
        link.siblings.push_back(sb);
      }
    link.conflicts.assign(link.blocking_lanes.size(), Conflict{});
    const bool from_internal = net.lanes[link.from_lane].internal;
    // A link into a split left turn (SUMO's cont link) goes on to wait at its internal junction.
    const Lane& own_lane = net.lanes[link.next_lane];
    const bool own_waits_inside = !from_internal && own_lane.internal && !own_lane.links.empty() &&
                                  net.lanes[net.links[own_lane.links.front()].next_lane].internal;
    for (size_t k = 0; k < link.blocking_lanes.size(); ++k) {
      const int foe = link.blocking_lanes[k];
      Conflict& c = link.conflicts[k];
      const Lane& foe_lane = net.lanes[foe];
      // A foe lane whose vehicles go on to a further internal lane waits there (a split left turn).
      const bool foe_waits_inside =
          !foe_lane.links.empty() && net.lanes[net.links[foe_lane.links.front()].next_lane].internal;
      if (merges_into(net, foe, link.target_lane)) {
        c.kind = ConflictKind::Follow;
        // Where the two lanes start to overlap (a vehicle past it is in the way of the other).
        const double overlap = 0.5 * (net.lanes[link.next_lane].width_m + foe_lane.width_m);
        c.own_m = merge_zone_start(net.lanes[link.next_lane], foe_lane, overlap);
        c.foe_m = merge_zone_start(foe_lane, net.lanes[link.next_lane], overlap);
      } else if (own_waits_inside && foe_waits_inside) {
        c.kind = ConflictKind::None;  // opposite split left turns pass each other (SUMO: a cont link is always open)
      } else if (from_internal || foe_waits_inside || !net.lanes[link.next_lane].internal) {
        c.kind = ConflictKind::Close;  // SUMO: stop at the internal junction / brake for a waiting turn at once
        // Where the shapes cross, a foe whose back has cleared that point no longer closes the link.
        const Lane& own = net.lanes[link.next_lane];
        c.own_m = crossing_point(own, foe_lane);
        c.foe_m = crossing_point(foe_lane, own);
      } else {
        const Lane& own = net.lanes[link.next_lane];
        const double own_m = crossing_point(own, foe_lane);
        const double foe_m = crossing_point(foe_lane, own);
        if (own_m < 0.0 || foe_m < 0.0) {
          c.kind = ConflictKind::None;
        } else {
          c.kind = ConflictKind::Cross;
          c.own_m = own_m;
          c.foe_m = foe_m;
        }
      }
    }
  }
}

}  // namespace fastsim
