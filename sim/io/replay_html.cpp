// The replay page: the template (sim/io/replay_template.html, embedded at build time) with the data as
// one JSON object in place of its marker. The map is plain JSON (a few kilobytes); the frames are
// little-endian typed arrays in base64, one string per column, so that the page decodes them without
// parsing a number per vehicle and a congested 1200 s episode stays a few megabytes.
#include "sim/io/replay_html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <sstream>

#include "sim/common/error.hpp"

namespace fastsim {

namespace {

const char kTemplate[] =
#include "sim/io/replay_page.inc"
    ;
const char kMarker[] = "%%FASTSIM_REPLAY_DATA%%";

double centimetres(double v) { return std::round(v * 100.0) / 100.0; }

template <class T>
std::string column(const std::vector<T>& v) {
  // Little-endian on every machine this builds for; the page reads the bytes as the same typed array.
  return base64_encode(v.data(), v.size() * sizeof(T));
}

// Junction outlines come from the .net.xml itself: the simulator has no use for them, only the drawing.
nlohmann::json junction_shapes(const Network& net) {
  nlohmann::json out = nlohmann::json::array();
  pugi::xml_document doc;
  if (net.source_file.empty() || !doc.load_file(net.source_file.c_str())) return out;
  for (const pugi::xml_node j : doc.child("net").children("junction")) {
    if (std::string(j.attribute("type").as_string()) == "internal") continue;
    std::istringstream in(j.attribute("shape").as_string());
    nlohmann::json pts = nlohmann::json::array();
    for (std::string tok; in >> tok;) {
      double x = 0.0, y = 0.0;
      if (std::sscanf(tok.c_str(), "%lf,%lf", &x, &y) != 2 || !std::isfinite(x) || !std::isfinite(y)) {
        pts.clear();
        break;
      }
      pts.push_back(centimetres(x));
      pts.push_back(centimetres(y));
    }
    if (pts.size() >= 6) out.push_back(pts);
  }
  return out;
}

nlohmann::json map_json(const Network& net) {
  nlohmann::json lanes = nlohmann::json::array();
  for (const Lane& l : net.lanes) {
    nlohmann::json lane = {l.internal ? 1 : 0, centimetres(l.width_m)};
    for (const Point& p : l.shape) {
      lane.push_back(centimetres(p.x));
      lane.push_back(centimetres(p.y));
    }
    lanes.push_back(lane);
  }
  // Each recorded link's stop line: the end of its lane, and its share of the lane's width when
  // several links leave one lane (turn lanes at an intersection).
  nlohmann::json links = nlohmann::json::array();
  for (int l : replay_signal_links(net)) {
    const int from = net.links[l].from_lane;
    const std::vector<int>& siblings = net.lanes[from].links;
    const int k = static_cast<int>(std::find(siblings.begin(), siblings.end(), l) - siblings.begin());
    double heading = 0.0;
    const Point p = net.position_at(from, net.lanes[from].length_m, &heading);
    links.push_back({centimetres(p.x), centimetres(p.y), std::round(heading * 1e4) / 1e4,
                     centimetres(net.lanes[from].width_m), k, static_cast<int>(siblings.size())});
  }
  const ReplayGrid g = replay_grid(net);
  return {{"box", {net.min_x, net.min_y, net.max_x, net.max_y}},
          {"grid", {{"cx", g.centre_x}, {"cy", g.centre_y}, {"q", g.quantum_m}}},
          {"lanes", lanes},
          {"junctions", junction_shapes(net)},
          {"links", links}};
}

nlohmann::json run_json(const ReplayRun& r) {
  uint32_t max_id = 0;
  for (uint32_t id : r.id) max_id = std::max(max_id, id);
  const bool narrow_ids = max_id <= 0xffff;
  std::vector<uint16_t> ids16;
  if (narrow_ids) ids16.assign(r.id.begin(), r.id.end());
  return {{"label", r.label},
          {"time", r.time_s},
          {"vehicles", r.x.size()},
          {"idBytes", narrow_ids ? 2 : 4},
          {"b64",
           {{"count", column(r.count)},
            {"x", column(r.x)},
            {"y", column(r.y)},
            {"heading", column(r.heading)},
            {"speed", column(r.speed)},
            {"length", column(r.length)},
            {"tag", column(r.tag)},
            {"id", narrow_ids ? column(ids16) : column(r.id)},
            {"signals", column(r.signals)},
            {"scheduled", column(r.scheduled)},
            {"left", column(r.left)},
            {"present", column(r.present)},
            {"waiting", column(r.waiting)}}}};
}

}  // namespace

std::string base64_encode(const void* data, size_t bytes) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes; i += 3) {
    const uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes) {
    const uint32_t v = (p[i] << 16) | (i + 1 < bytes ? p[i + 1] << 8 : 0);
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void write_replay_html(std::ostream& out, const Network& net, const ReplayDocument& doc) {
  nlohmann::json data = {{"format", 1}, {"title", doc.title}, {"map", map_json(net)}};
  nlohmann::json legend = nlohmann::json::array();
  for (const ReplayLegendEntry& e : doc.legend) legend.push_back({e.name, e.colour});
  data["legend"] = legend;
  data["runs"] = nlohmann::json::array();
  for (const ReplayRun* r : doc.runs) {
    if (r->time_s.empty()) throw InputError("replay: the run '" + r->label + "' recorded no frame");
    data["runs"].push_back(run_json(*r));
  }
  if (doc.runs.empty()) throw InputError("replay: no run to show");
  // Inside <script>, "</" could close the element early: JSON allows the escaped form "<\/".
  std::string text = data.dump();
  for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) text.replace(at, 2, "<\\/");
  const std::string page = kTemplate;
  const size_t marker = page.find(kMarker);
  if (marker == std::string::npos) throw InvariantError("replay template has no data marker");
  out << page.substr(0, marker) << text << page.substr(marker + sizeof kMarker - 1);
}

}  // namespace fastsim
