// The link rules from the junctions' request tables (sim/net/junction_requests.hpp).
#include "sim/net/junction_requests.hpp"

#include <algorithm>

#include "sim/common/error.hpp"

namespace fastsim {
namespace {

[[noreturn]] void fail(const Network& nw, const std::string& what) { throw InputError(nw.source_file + ": " + what); }

// The request index of each junction link, and where chains of internal lanes end.
void assign_requests(Network& nw, const JunctionRequests& t) {
  // Request index of each junction link: its via lane, or for a left turn split by an internal junction
  // the later internal lane of the chain, is the junction's intLane at that index.
  for (size_t li = 0; li < nw.links.size(); ++li) {
    Link& link = nw.links[li];
    if (nw.lanes[link.from_lane].internal) continue;
    int lane = link.next_lane;
    auto req = t.request_of_via.find(lane);
    for (int guard = 0;
         guard < 8 && req == t.request_of_via.end() && nw.lanes[lane].internal && !nw.lanes[lane].links.empty();
         ++guard) {
      lane = nw.links[nw.lanes[lane].links.front()].next_lane;
      req = t.request_of_via.find(lane);
    }
    if (req == t.request_of_via.end())
      fail(nw, "via lane '" + nw.lanes[link.next_lane].id + "' is in no junction's intLanes");
    link.junction = req->second.first;
    link.request_index = req->second.second;
    nw.junctions[link.junction].request_links[link.request_index] = static_cast<int>(li);
  }
  // Links out of internal lanes towards further internal lanes take the final edge of their chain.
  for (Link& link : nw.links)
    if (link.to_edge < 0) {
      int lane = link.next_lane;
      for (int guard = 0; guard < 8 && nw.lanes[lane].internal && !nw.lanes[lane].links.empty(); ++guard)
        lane = nw.links[nw.lanes[lane].links.front()].next_lane;
      link.to_edge = nw.lanes[lane].edge;
    }
  for (Link& link : nw.links) {
    int lane = link.next_lane;
    for (int guard = 0; guard < 8 && nw.lanes[lane].internal && !nw.lanes[lane].links.empty(); ++guard)
      lane = nw.links[nw.lanes[lane].links.front()].next_lane;
    link.target_lane = lane;
  }
}

// Foes and right of way at priority junctions and traffic lights.
void junction_rules(Network& nw, const JunctionRequests& t) {
  // Foes from the request tables (bit i from the right is request index i).
  for (size_t j = 0; j < nw.junctions.size(); ++j) {
    const Junction& junc = nw.junctions[j];
    for (size_t i = 0; i < junc.request_links.size(); ++i) {
      const int li = junc.request_links[i];
      if (li < 0) continue;
      const std::string& bits = t.foes_of[j][i];
      for (size_t k = 0; k < bits.size(); ++k)
        if (bits[bits.size() - 1 - k] == '1' && junc.request_links[k] >= 0)
          nw.links[li].foes.push_back(junc.request_links[k]);
      if (nw.links[li].state == LinkState::Zipper && nw.links[li].foes.size() != 1)
        fail(nw, "junction '" + junc.id + "': a zipper link must have exactly one foe (two lanes merging into one)");
      if (junc.type != JunctionType::Priority && junc.type != JunctionType::TrafficLight) continue;
      // Priority junctions: yield per the response bits; blocked while a foe's conflict lane is occupied.
      const std::string& resp = t.response_of[j][i];
      // A link with an internal junction (cont="1", a main-road left turn) enters without yielding and
      // yields at its waiting point inside the junction.
      // (At a traffic light the signal gives the right of way: nobody yields, see read_traffic_lights.)
      nw.links[li].has_priority = nw.links[li].state != LinkState::Minor;
      for (size_t k = 0; k < resp.size(); ++k)
        if (resp[resp.size() - 1 - k] == '1' && junc.request_links[k] >= 0)
          nw.links[li].responds_to.push_back(junc.request_links[k]);
      if (!t.cont_of[j][i] && junc.type == JunctionType::Priority) nw.links[li].must_yield = nw.links[li].responds_to;
      for (int f : nw.links[li].foes) {
        const int conflict = t.int_lanes_of[j][nw.links[f].request_index];
        nw.links[li].blocking_lanes.push_back(conflict);
        // A yielding link whose path crosses a foe left turn also waits while that turn waits inside the
        // junction before its conflict lane: both would otherwise start into the crossing at once.
        // (Merging ones are followed instead; major links never wait for it, so it cannot block them.)
        if (nw.links[li].state == LinkState::Minor && nw.links[f].next_lane != conflict &&
            nw.links[f].to_edge != nw.links[li].to_edge)
          nw.links[li].blocking_lanes.push_back(nw.links[f].next_lane);
      }
      if (nw.links[li].state == LinkState::Minor && nw.links[li].must_yield.empty())
        nw.links[li].state = LinkState::Major;  // 'm' without anybody to yield to
    }
  }
}

// Internal junctions: the waiting point of a left turn inside the junction.
void internal_junction_rules(Network& nw, const JunctionRequests& t) {
  // Internal junctions (a left turn waiting inside the junction): the link out of the waiting internal
  // lane yields to the links of the junction's incoming lanes that cross it and to the internal lanes
  // listed as its foes.
  for (size_t j = 0; j < nw.junctions.size(); ++j) {
    if (nw.junctions[j].type != JunctionType::Internal) continue;
    const auto own = nw.lane_by_id.find(nw.junctions[j].id);
    if (own == nw.lane_by_id.end()) fail(nw, "internal junction '" + nw.junctions[j].id + "' names no internal lane");
    const std::vector<int>& ints = t.int_lanes_of[j];
    for (int from : t.inc_lanes_of[j]) {
      if (!nw.lanes[from].internal) continue;
      for (int li : nw.lanes[from].links) {
        Link& link = nw.links[li];
        if (link.next_lane != own->second) continue;
        link.blocking_lanes = ints;
        for (int other : t.inc_lanes_of[j])
          if (!nw.lanes[other].internal)
            for (int ol : nw.lanes[other].links)
              if (std::find(ints.begin(), ints.end(), nw.links[ol].next_lane) != ints.end())
                link.must_yield.push_back(ol);
        if (link.must_yield.empty() && link.state == LinkState::Minor) link.state = LinkState::Major;
      }
    }
  }
}

}  // namespace

void apply_junction_requests(Network& nw, const JunctionRequests& t) {
  assign_requests(nw, t);
  junction_rules(nw, t);
  internal_junction_rules(nw, t);
}

}  // namespace fastsim
