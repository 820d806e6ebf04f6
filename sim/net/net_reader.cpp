// SUMO .net.xml import. Every rejection names the file and the offending element.
#include "sim/net/net_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <pugixml.hpp>
#include <sstream>

#include "sim/common/error.hpp"
#include "sim/net/junction_conflicts.hpp"
#include "sim/net/junction_requests.hpp"
#include "sim/junctions/signals.hpp"

namespace fastsim {
namespace {

struct Reader {
  std::string path;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(path + ": " + what); }

  std::string attr(const pugi::xml_node& n, const char* name) const {
    const pugi::xml_attribute a = n.attribute(name);
    if (!a) fail(std::string("<") + n.name() + "> without attribute '" + name + "'" + where(n));
    return a.value();
  }

  std::string where(const pugi::xml_node& n) const {
    const char* id = n.attribute("id").value();
    return *id ? std::string(" (id '") + id + "')" : std::string();
  }

  double number(const pugi::xml_node& n, const char* name) const {
    const std::string s = attr(n, name);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
      fail(std::string("<") + n.name() + ">" + where(n) + ": attribute '" + name + "' is not a number: '" + s + "'");
    return v;
  }

  int integer(const pugi::xml_node& n, const char* name) const {
    const double v = number(n, name);
    if (v != std::floor(v) || v < 0 || v > 1e6)
      fail(std::string("<") + n.name() + ">" + where(n) + ": attribute '" + name + "' is not a lane index");
    return static_cast<int>(v);
  }

  std::vector<Point> shape(const pugi::xml_node& n) const {
    std::vector<Point> pts;
    std::istringstream in(attr(n, "shape"));
    std::string tok;
    while (in >> tok) {
      // "x,y" or "x,y,z" (z ignored)
      const char* begin = tok.c_str();
      char* end_x = nullptr;
      char* end_y = nullptr;
      Point p;
      p.x = std::strtod(begin, &end_x);
      bool ok = end_x != begin && *end_x == ',';
      if (ok) {
        p.y = std::strtod(end_x + 1, &end_y);
        ok = end_y != end_x + 1 && (*end_y == '\0' || *end_y == ',') && std::isfinite(p.x) && std::isfinite(p.y);
      }
      if (!ok) fail(std::string("<lane>") + where(n) + ": malformed shape point '" + tok + "'");
      pts.push_back(p);
    }
    if (pts.size() < 2) fail(std::string("<lane>") + where(n) + ": shape needs at least two points");
    return pts;
  }
};

JunctionType junction_type(const Reader& r, const pugi::xml_node& j) {
  const std::string t = r.attr(j, "type");
  if (t == "dead_end") return JunctionType::DeadEnd;
  if (t == "priority") return JunctionType::Priority;
  if (t == "zipper") return JunctionType::Zipper;
  if (t == "internal") return JunctionType::Internal;
  if (t == "traffic_light") return JunctionType::TrafficLight;
  if (t.rfind("traffic_light", 0) == 0)
    r.fail("junction '" + std::string(j.attribute("id").value()) + "' is a traffic light of type '" + t +
           "', which fastsim does not model (only 'traffic_light')");
  r.fail("junction '" + std::string(j.attribute("id").value()) + "' has unsupported type '" + t + "'");
}

LinkState link_state(const Reader& r, const pugi::xml_node& c) {
  const std::string s = r.attr(c, "state");
  // A signalised link: its light decides (the letter in the net is only the state at build time).
  if (c.attribute("tl")) return LinkState::Major;
  if (s == "M") return LinkState::Major;
  if (s == "Z") return LinkState::Zipper;
  if (s == "m") return LinkState::Minor;
  r.fail("<connection from='" + std::string(c.attribute("from").value()) + "' to='" + c.attribute("to").value() +
         "'> has link state '" + s + "'; only major (M), minor (m) and zipper (Z) links are modelled");
}

TurnDir turn_dir(const Reader& r, const pugi::xml_node& c) {
  const std::string d = c.attribute("dir").value();
  if (d == "l" || d == "L" || d == "t") return TurnDir::Left;
  if (d == "r" || d == "R") return TurnDir::Right;
  if (d.empty() || d == "s") return TurnDir::Straight;
  r.fail("<connection from='" + std::string(c.attribute("from").value()) + "' to='" + c.attribute("to").value() +
         "'> has unknown direction '" + d + "'");
}

void finish_lane_geometry(Lane& lane) {
  lane.shape_offset_m.assign(lane.shape.size(), 0.0);
  for (size_t i = 1; i < lane.shape.size(); ++i) {
    const double dx = lane.shape[i].x - lane.shape[i - 1].x, dy = lane.shape[i].y - lane.shape[i - 1].y;
    lane.shape_offset_m[i] = lane.shape_offset_m[i - 1] + std::sqrt(dx * dx + dy * dy);
  }
}

// Static programs (<tlLogic type="static" offset="0">) and the links they control (connections with
// tl/linkIndex). Signal states letters are checked here, once.
void read_traffic_lights(const Reader& r, const pugi::xml_node& net, Network& nw) {
  for (pugi::xml_node t : net.children("tlLogic")) {
    TrafficLight tl;
    tl.id = r.attr(t, "id");
    const std::string where = "<tlLogic id='" + tl.id + "'>";
    if (nw.traffic_light_index(tl.id) >= 0) r.fail(where + " appears twice (one program per light is modelled)");
    if (std::string(t.attribute("type").value()) != "static")
      r.fail(where + " has type '" + t.attribute("type").value() + "'; only static programs are modelled");
    if (t.attribute("offset") && r.number(t, "offset") != 0.0)
      r.fail(where + " has a non-zero offset, which fastsim does not model");
    for (pugi::xml_node ph : t.children("phase")) {
      SignalPhase phase;
      phase.duration_s = r.number(ph, "duration");
      phase.state = r.attr(ph, "state");
      if (!(phase.duration_s > 0.0)) r.fail(where + ": a phase has a non-positive duration");
      if (!tl.phases.empty() && phase.state.size() != tl.phases.front().state.size())
        r.fail(where + ": phases have state strings of different lengths");
      for (char c : phase.state) {
        try {
          signal_state_of(c, where);
        } catch (const InputError& e) {
          r.fail(e.what());
        }
      }
      tl.phases.push_back(phase);
    }
    if (tl.phases.empty()) r.fail(where + " has no <phase>");
    tl.links.assign(tl.phases.front().state.size(), -1);
    nw.traffic_lights.push_back(std::move(tl));
  }
  int li = 0;
  for (pugi::xml_node c : net.children("connection")) {
    const int link = li++;
    if (!c.attribute("tl")) continue;
    const std::string id = c.attribute("tl").value();
    const int tl = nw.traffic_light_index(id);
    const std::string where = "<connection from='" + std::string(c.attribute("from").value()) + "' to='" +
                              c.attribute("to").value() + "'>";
    if (tl < 0) r.fail(where + " names traffic light '" + id + "', which has no <tlLogic>");
    const int index = r.integer(c, "linkIndex");
    TrafficLight& light = nw.traffic_lights[tl];
    if (index >= static_cast<int>(light.links.size()))
      r.fail(where + ": linkIndex " + std::to_string(index) + " is beyond the state strings of light '" + id + "'");
    if (light.links[index] >= 0) r.fail(where + ": linkIndex " + std::to_string(index) + " of light '" + id + "' is used twice");
    light.links[index] = link;
    nw.links[link].signal = tl;
    nw.links[link].signal_index = index;
  }
}

// The <edge> elements with their lanes (geometry, neighbours by index).
void read_edges(const Reader& r, const pugi::xml_node& net, Network& nw) {
  for (pugi::xml_node e : net.children("edge")) {
    Edge edge;
    edge.id = r.attr(e, "id");
    const std::string function = e.attribute("function").value();
    if (!function.empty() && function != "internal" && function != "normal")
      r.fail("edge '" + edge.id + "' has unsupported function '" + function + "'");
    edge.internal = function == "internal";
    if (nw.edge_by_id.count(edge.id)) r.fail("duplicate edge id '" + edge.id + "'");
    const int edge_idx = static_cast<int>(nw.edges.size());
    for (pugi::xml_node l : e.children("lane")) {
      Lane lane;
      lane.id = r.attr(l, "id");
      lane.edge = edge_idx;
      lane.index = r.integer(l, "index");
      lane.length_m = r.number(l, "length");
      lane.speed_mps = r.number(l, "speed");
      if (lane.length_m <= 0.0) r.fail("<lane id='" + lane.id + "'> has non-positive length");
      if (lane.speed_mps <= 0.0) r.fail("<lane id='" + lane.id + "'> has non-positive speed");
      if (l.attribute("width")) lane.width_m = r.number(l, "width");
      if (lane.width_m <= 0.0) r.fail("<lane id='" + lane.id + "'> has non-positive width");
      lane.internal = edge.internal;
      const std::string acc = l.attribute("acceleration").value();
      lane.acceleration = acc == "1" || acc == "true";
      lane.shape = r.shape(l);
      finish_lane_geometry(lane);
      if (nw.lane_by_id.count(lane.id)) r.fail("duplicate lane id '" + lane.id + "'");
      nw.lane_by_id[lane.id] = static_cast<int>(nw.lanes.size());
      edge.lanes.push_back(static_cast<int>(nw.lanes.size()));
      nw.lanes.push_back(std::move(lane));
    }
    if (edge.lanes.empty()) r.fail("edge '" + edge.id + "' has no lanes");
    std::sort(edge.lanes.begin(), edge.lanes.end(),
              [&](int a, int b) { return nw.lanes[a].index < nw.lanes[b].index; });
    for (size_t i = 0; i < edge.lanes.size(); ++i) {
      if (nw.lanes[edge.lanes[i]].index != static_cast<int>(i))
        r.fail("edge '" + edge.id + "' has non-contiguous lane indices");
      if (i > 0) nw.lanes[edge.lanes[i]].right = edge.lanes[i - 1];
      if (i + 1 < edge.lanes.size()) nw.lanes[edge.lanes[i]].left = edge.lanes[i + 1];
    }
    nw.edge_by_id[edge.id] = edge_idx;
    nw.edges.push_back(std::move(edge));
  }
  if (nw.edges.empty()) r.fail("no <edge> elements");
}

// The <junction> elements with their request tables (read per request index).
JunctionRequests read_junctions(const Reader& r, const pugi::xml_node& net, Network& nw) {
  JunctionRequests t;
  for (pugi::xml_node j : net.children("junction")) {
    Junction junc;
    junc.id = r.attr(j, "id");
    junc.type = junction_type(r, j);
    junc.center = {r.number(j, "x"), r.number(j, "y")};
    const int jidx = static_cast<int>(nw.junctions.size());
    std::istringstream ints(j.attribute("intLanes").value());
    std::vector<int> int_lanes;
    for (std::string id; ints >> id;) {
      const auto it = nw.lane_by_id.find(id);
      if (it == nw.lane_by_id.end()) r.fail("junction '" + junc.id + "' lists unknown internal lane '" + id + "'");
      int_lanes.push_back(it->second);
    }
    std::vector<int> inc_lanes;
    std::istringstream incs(j.attribute("incLanes").value());
    for (std::string id; incs >> id;) {
      const auto it = nw.lane_by_id.find(id);
      if (it == nw.lane_by_id.end()) r.fail("junction '" + junc.id + "' lists unknown incoming lane '" + id + "'");
      inc_lanes.push_back(it->second);
    }
    std::vector<std::string> foes(int_lanes.size()), response(int_lanes.size());
    std::vector<uint8_t> cont(int_lanes.size(), 0);
    for (pugi::xml_node q : j.children("request")) {
      const int idx = r.integer(q, "index");
      if (idx >= static_cast<int>(int_lanes.size()))
        r.fail("junction '" + junc.id + "': request index " + std::to_string(idx) + " has no internal lane");
      foes[idx] = r.attr(q, "foes");
      response[idx] = r.attr(q, "response");
      cont[idx] = std::string(q.attribute("cont").value()) == "1";
      if (foes[idx].size() != int_lanes.size() || response[idx].size() != int_lanes.size())
        r.fail("junction '" + junc.id + "': request " + std::to_string(idx) + " foes/response has the wrong length");
    }
    if (junc.type != JunctionType::Internal)
      for (size_t i = 0; i < int_lanes.size(); ++i) t.request_of_via[int_lanes[i]] = {jidx, static_cast<int>(i)};
    t.int_lanes_of.push_back(int_lanes);
    t.inc_lanes_of.push_back(inc_lanes);
    t.response_of.push_back(std::move(response));
    t.cont_of.push_back(std::move(cont));
    junc.request_links.assign(int_lanes.size(), -1);
    t.junction_by_id[junc.id] = jidx;
    t.foes_of.push_back(std::move(foes));
    nw.junctions.push_back(std::move(junc));
  }
  return t;
}

// Each normal edge's junctions at both ends.
void attach_edges_to_junctions(const Reader& r, const pugi::xml_node& net, Network& nw, const JunctionRequests& t) {
  for (pugi::xml_node e : net.children("edge")) {
    const std::string from = e.attribute("from").value(), to = e.attribute("to").value();
    Edge& edge = nw.edges[nw.edge_by_id.at(e.attribute("id").value())];
    if (edge.internal) continue;
    const auto jf = t.junction_by_id.find(from), jt = t.junction_by_id.find(to);
    if (jf == t.junction_by_id.end() || jt == t.junction_by_id.end())
      r.fail("edge '" + edge.id + "' refers to an unknown junction");
    edge.from_junction = jf->second;
    edge.to_junction = jt->second;
  }
}

// The <connection> elements as links: from lane, via (internal) lane, target edge, state and direction.
void read_connections(const Reader& r, const pugi::xml_node& net, Network& nw) {
  for (pugi::xml_node c : net.children("connection")) {
    const std::string from = r.attr(c, "from"), to = r.attr(c, "to");
    const int fe = nw.edge_index(from), te = nw.edge_index(to);
    if (fe < 0 || te < 0) r.fail("<connection from='" + from + "' to='" + to + "'> refers to an unknown edge");
    const int fl = r.integer(c, "fromLane"), tl = r.integer(c, "toLane");
    if (fl >= static_cast<int>(nw.edges[fe].lanes.size()) || tl >= static_cast<int>(nw.edges[te].lanes.size()))
      r.fail("<connection from='" + from + "' to='" + to + "'> refers to a lane index the edge does not have");
    Link link;
    link.from_lane = nw.edges[fe].lanes[fl];
    link.to_edge = te;
    link.state = link_state(r, c);
    link.dir = turn_dir(r, c);
    const std::string via = c.attribute("via").value();
    if (!via.empty()) {
      const auto it = nw.lane_by_id.find(via);
      if (it == nw.lane_by_id.end()) r.fail("<connection from='" + from + "'> has unknown via lane '" + via + "'");
      link.next_lane = it->second;
    } else {
      link.next_lane = nw.edges[te].lanes[tl];
    }
    if (nw.edges[te].internal) {
      // an internal lane continuing into the next internal lane of a split left turn
      link.to_edge = -1;
    }
    if (!nw.edges[fe].internal && via.empty())
      r.fail("<connection from='" + from + "' to='" + to +
             "'> has no internal lane; build the net with internal links (netconvert default)");
    const int lidx = static_cast<int>(nw.links.size());
    nw.lanes[link.from_lane].links.push_back(lidx);
    nw.lanes[link.next_lane].incoming.push_back(link.from_lane);
    if (nw.lanes[link.next_lane].internal) {
      // SUMO builds one internal lane per connection; the junction rules look a lane's link up by it.
      if (nw.lanes[link.next_lane].entered_by_link >= 0)
        r.fail("internal lane '" + nw.lanes[link.next_lane].id + "' is the via of two connections");
      nw.lanes[link.next_lane].entered_by_link = lidx;
    }
    nw.links.push_back(link);
  }
  for (const Lane& lane : nw.lanes)
    if (lane.internal && lane.entered_by_link < 0)
      r.fail("internal lane '" + lane.id + "' is the via of no connection");
}

Network network_from_document(const pugi::xml_document& doc, const std::string& path) {
  Reader r{path};
  const pugi::xml_node net = doc.child("net");
  if (!net) r.fail("no <net> root element (is this a SUMO .net.xml?)");

  Network nw;
  nw.source_file = path;
  read_edges(r, net, nw);
  const JunctionRequests requests = read_junctions(r, net, nw);
  attach_edges_to_junctions(r, net, nw, requests);
  read_connections(r, net, nw);
  read_traffic_lights(r, net, nw);
  apply_junction_requests(nw, requests);
  compute_junction_conflicts(nw);
  nw.min_x = nw.min_y = 1e300;
  nw.max_x = nw.max_y = -1e300;
  for (const Lane& lane : nw.lanes)
    for (const Point& p : lane.shape) {
      nw.min_x = std::min(nw.min_x, p.x);
      nw.min_y = std::min(nw.min_y, p.y);
      nw.max_x = std::max(nw.max_x, p.x);
      nw.max_y = std::max(nw.max_y, p.y);
    }
  return nw;
}

}  // namespace

Network read_net_xml(const std::string& path) {
  // pugixml reads a directory as a file of its apparent size and reports "Could not allocate memory".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a network file");
  pugi::xml_document doc;
  const pugi::xml_parse_result res = doc.load_file(path.c_str());
  if (!res) {
    if (res.status == pugi::status_file_not_found || res.status == pugi::status_io_error)
      throw InputError(path + ": cannot open network file");
    throw InputError(path + ": malformed XML at byte " + std::to_string(res.offset) + ": " + res.description());
  }
  return network_from_document(doc, path);
}

Network parse_net_xml(const std::string& text, const std::string& source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result res = doc.load_buffer(text.data(), text.size());
  if (!res)
    throw InputError(source + ": malformed XML at byte " + std::to_string(res.offset) + ": " + res.description());
  return network_from_document(doc, source);
}

}  // namespace fastsim
