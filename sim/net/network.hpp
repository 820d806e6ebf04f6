// The immutable road network: lanes, edges, links and junctions as read from a SUMO .net.xml.
// Built once and shared const& by every environment; all cross references are integer indices.
#pragma once
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace fastsim {

struct Point {
  double x = 0.0, y = 0.0;
};

// Right-of-way class of a link, from the connection's `state` attribute.
enum class LinkState : uint8_t {
  Major,   // 'M': has priority, never yields to approaching vehicles
  Minor,   // 'm': yields to the approaching vehicles of its must-yield links (gap acceptance)
  Zipper,  // 'Z': two merging lanes take turns
};

// The turn a link makes (its `dir`), for turn signals.
enum class TurnDir : uint8_t { Straight, Right, Left };

enum class JunctionType : uint8_t { DeadEnd, Priority, Zipper, Internal, TrafficLight };

// What a traffic light shows a link (SUMO's link state letters): G green (go, no yielding), y/Y
// yellow (stop if still able to, else go), r/u red (stop at the stop line), O/o off (the link's own
// right of way). SUMO's 'g' (green that yields) and 's' (stop sign) are not modelled.
enum class SignalState : uint8_t { Off, Green, Yellow, Red };

// One phase of a static signal program.
struct SignalPhase {
  double duration_s = 0.0;
  std::string state;  // one letter per controlled link, by link index
};

// A SUMO tlLogic (static program, offset 0) and the links it controls.
struct TrafficLight {
  std::string id;
  std::vector<SignalPhase> phases;
  std::vector<int> links;  // network link by the tlLogic's link index
};

struct Lane {
  std::string id;
  int edge = -1;  // owning edge
  int index = 0;  // lane index within the edge, 0 = rightmost
  double length_m = 0.0;
  double speed_mps = 0.0;
  double width_m = 3.2;   // SUMO's default lane width
  bool internal = false;  // a junction-internal lane
  bool acceleration = false;
  std::vector<Point> shape;
  std::vector<double> shape_offset_m;  // distance along the shape at each shape point
  int left = -1, right = -1;           // neighbour lanes on the same edge
  std::vector<int> links;              // outgoing links
  std::vector<int> incoming;           // lanes that have a link into this lane
  int entered_by_link = -1;            // for an internal lane: the link it belongs to
};

struct Edge {
  std::string id;
  bool internal = false;
  std::vector<int> lanes;  // by lane index, rightmost first
  int from_junction = -1, to_junction = -1;
};

// How a link's internal lane meets one of its blocking lanes (SUMO's MSLink::setRequestInformation).
enum class ConflictKind : uint8_t {
  Follow,  // it merges into our target lane: its vehicles are followed by distance to the merge
  Close,   // the link stays closed while it is occupied (a left turn waiting at its internal junction,
           // and every conflict of a link out of an internal junction)
  Cross,   // the paths cross: its vehicles are link leaders, braked for before the crossing point
  None,    // a foe in the request table whose path does not meet ours: ignored
};
struct Conflict {
  ConflictKind kind = ConflictKind::Close;
  double own_m = 0.0;  // Cross (and Close where the shapes cross, else -1): from the start of our internal
                       // lane to the crossing point (SUMO's lane length minus lengthBehindCrossing: the
                       // intersection less half the foe lane's width)
  double foe_m = 0.0;  // the same point from the start of the foe lane
  // (Follow: own_m / foe_m are where each lane starts to overlap the other before the merge point.)
};

// Another link from the same lane (SUMO's same-source foe): the two internal lanes start together and
// part at the divergence point, up to which their vehicles follow each other.
struct Sibling {
  int lane = -1;       // the other link's internal lane
  double own_m = 0.0;  // from the start of our internal lane to the divergence point
  double foe_m = 0.0;  // from the start of the other lane to it
};

struct Link {
  int from_lane = -1;
  int next_lane = -1;    // the lane entered next: the internal (via) lane, or the target lane
  int to_edge = -1;      // the normal edge this link leads to (route matching)
  int target_lane = -1;  // the normal lane it leads to, after its internal lanes
  int junction = -1;
  int request_index = -1;  // index in the junction's request table, -1 for links out of internal lanes
  LinkState state = LinkState::Major;
  TurnDir dir = TurnDir::Straight;
  int signal = -1;        // the traffic light controlling this link, -1 if none
  int signal_index = -1;  // its index in that light's state strings
  std::vector<int> foes;  // links whose vehicles conflict with this one (zipper: the other merging link)
  // Right of way at priority junctions (SUMO's MSLink::opened). A minor link yields to the vehicles
  // approaching its must-yield links (the junction's response bits; for a left turn waiting inside the
  // junction, the oncoming links through its internal junction). Any link stays closed while one of its
  // blocking lanes (the conflict lanes of its foes, i.e. vehicles already inside the junction) is occupied.
  std::vector<int> must_yield;
  // SUMO's junction logic for the order inside the junction (MSVehicle::isLeader): whether the net gives
  // this link priority ('M', before any rewriting of state) and the links its response bits name, also
  // for a left turn that yields only inside.
  bool has_priority = true;
  std::vector<int> responds_to;
  std::vector<int> blocking_lanes;
  std::vector<Conflict> conflicts;  // parallel to blocking_lanes (sim/net/junction_conflicts.hpp)
  std::vector<Sibling> siblings;    // links from the same normal lane into internal lanes
  bool needs_decision() const { return state != LinkState::Major || !blocking_lanes.empty(); }
};

struct Junction {
  std::string id;
  JunctionType type = JunctionType::DeadEnd;
  Point center;
  std::vector<int> request_links;  // link by request index
};

struct Network {
  std::string source_file;
  std::vector<Lane> lanes;
  std::vector<Edge> edges;
  std::vector<Link> links;
  std::vector<Junction> junctions;
  std::vector<TrafficLight> traffic_lights;
  std::unordered_map<std::string, int> edge_by_id;
  std::unordered_map<std::string, int> lane_by_id;
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // bounding box of all lane shapes

  int edge_index(const std::string& id) const;           // -1 when absent
  int traffic_light_index(const std::string& id) const;  // -1 when absent
  // The link from `lane` to normal edge `to_edge`, -1 when the lane does not lead there.
  int link_towards(int lane, int to_edge) const {
    for (int l : lanes[lane].links)
      if (links[l].to_edge == to_edge) return l;
    return -1;
  }
  // Length of a link's internal lanes up to the normal lane it leads to (both parts of a split left turn).
  double internal_length(int link) const {
    double len = 0.0;
    int lane = links[link].next_lane;
    for (int guard = 0; guard < 8 && lanes[lane].internal; ++guard) {
      len += lanes[lane].length_m;
      if (lanes[lane].links.empty()) break;
      lane = links[lanes[lane].links.front()].next_lane;
    }
    return len;
  }
  // The link out of a link's first internal lane when it leads to another internal lane (a split left
  // turn's internal junction, where it waits for the oncoming traffic), else -1.
  int internal_junction_link(int link) const {
    const Lane& first = lanes[links[link].next_lane];
    if (!first.internal || first.links.empty()) return -1;
    const int inner = first.links.front();
    return lanes[links[inner].next_lane].internal ? inner : -1;
  }
  // Position and heading (radians, mathematical: 0 = +x, counter-clockwise) at `pos_m` along a lane.
  Point position_at(int lane, double pos_m, double* heading_rad = nullptr) const;
};

}  // namespace fastsim
