// The replay's recorder and page writer: base64 against RFC 4648's vectors, positions and signals as
// the page decodes them, one frame per decision over an episode, and a page that carries its data.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/common/error.hpp"
#include "sim/io/replay_html.hpp"
#include "sim/io/replay_recorder.hpp"
#include "sim/junctions/signals.hpp"
#include "sim/traffic/demand.hpp"
#include "sim/traffic/episode.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {

// Half a grid step (0.1 m on the committed maps): the quantisation's worst case.
constexpr double kGridTolM = 0.05 + 1e-9;

std::vector<uint8_t> decode_base64(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    const int v = value(c);
    if (v < 0) break;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((acc >> bits) & 0xff));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("base64 gives RFC 4648's test vectors", "[unit][replay]") {
  const std::pair<const char*, const char*> cases[] = {{"", ""},         {"f", "Zg=="},         {"fo", "Zm8="},
                                                       {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
                                                       {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : cases) CHECK(base64_encode(plain, std::strlen(plain)) == encoded);
  const unsigned char high[] = {0xff, 0xfe, 0x00};
  CHECK(base64_encode(high, 3) == "//4A");
}

TEST_CASE("a frame keeps each vehicle's position, heading, speed, tag and the signal states", "[unit][replay]") {
  auto w = test::empty_world("lane_drop");
  const int route = test::route_index(*w, "through");
  const int lane = test::lane_index(*w, "2_1");
  const int human = w->spawn_vehicle(route, VehicleKind::Human, lane, 123.456, 10.0);
  const int av = w->spawn_vehicle(route, VehicleKind::Av, test::lane_index(*w, "2_3"), 50.0, 0.05);
  set_signal_state(*w, w->net.traffic_light_index("3"), "rGGG");
  switch_signals(*w);
  ReplayRecorder rec(w->net, "run");
  rec.record(*w);
  std::vector<uint8_t> tags(w->capacity, 7);
  rec.record(*w, tags.data());

  const ReplayRun& r = rec.run();
  REQUIRE(r.count == std::vector<uint16_t>{2, 2});
  const ReplayGrid g = replay_grid(w->net);
  for (int k = 0; k < 2; ++k) {
    const int slot = r.id[k] == static_cast<uint32_t>(w->trip[human]) ? human : av;
    double heading = 0.0;
    const Point p = w->net.position_at(w->lane[slot], w->pos_m[slot], &heading);
    CHECK(std::abs(g.centre_x + r.x[k] * g.quantum_m - p.x) <= kGridTolM);
    CHECK(std::abs(g.centre_y + r.y[k] * g.quantum_m - p.y) <= kGridTolM);
    CHECK(r.heading[k] == 0);  // the lane drop runs along +x
    CHECK(r.length[k] == 50);  // 5 m in decimetres
    CHECK(r.tag[k] == (slot == av ? kReplayTagAv : kReplayTagHuman));
    CHECK(r.tag[2 + k] == 7);
    CHECK(r.speed[k] == (slot == av ? 0 : 40));  // stopped below 0.1 m/s; 10 m/s in 0.25 m/s steps
  }
  // The meter light's first link shows red, the others green; no virtual signal stops.
  const std::vector<int> links = replay_signal_links(w->net);
  REQUIRE(r.signals.size() == 2 * links.size());
  int red = 0, green = 0;
  for (size_t k = 0; k < links.size(); ++k) {
    const uint8_t s = r.signals[k];
    CHECK((s & kReplayAvStopBit) == 0);
    red += (s & kReplaySignalMask) == static_cast<uint8_t>(SignalState::Red);
    green += (s & kReplaySignalMask) == static_cast<uint8_t>(SignalState::Green);
  }
  CHECK(red == 1);
  CHECK(green == 3);
  CHECK(r.present == std::vector<uint32_t>{2, 2});
}

TEST_CASE("an episode is recorded once per decision, from its start to its end", "[unit][replay]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  SimConfig cfg;
  cfg.step_length_s = 0.5;  // two steps per decision: frames only on whole seconds
  World w(m.map.net, m.map.scenario, m.routes, cfg);
  Rng rng(3, 0);
  const std::vector<TripSpec> trips = constant_demand(m.map.scenario, {2000.0, 60.0, 0.2, false}, rng);
  ReplayRecorder rec(m.map.net, "nc");
  ReplayHooks hooks(rec, nullptr);
  run_trips(w, trips, 60.0, "", 1, &hooks);
  const ReplayRun& r = rec.run();
  REQUIRE(r.time_s.size() == 61);
  for (size_t f = 0; f < r.time_s.size(); ++f) CHECK(r.time_s[f] == Approx(static_cast<double>(f)));
  CHECK(r.count.front() == 0);
  CHECK(r.left.back() == static_cast<uint32_t>(w.stats.left));
  CHECK(r.present.back() == static_cast<uint32_t>(w.num_present()));
  size_t vehicles = 0;
  for (uint16_t c : r.count) vehicles += c;
  CHECK(vehicles == r.x.size());
  CHECK(r.scheduled.back() >= r.left.back() + r.present.back());  // the rest wait at the entry

  // The page holds the data as JSON in place of its marker, the columns as base64 of the same bytes.
  std::ostringstream page;
  write_replay_html(page, m.map.net, {"lane_drop test", replay_kind_legend(), {&r, &r}});
  const std::string html = page.str();
  CHECK(html.find("%%FASTSIM_REPLAY_DATA%%") == std::string::npos);
  const std::string open = "<script id=\"replay-data\" type=\"application/json\">";
  const size_t begin = html.find(open) + open.size();
  const nlohmann::json data = nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin));
  CHECK(data["title"] == "lane_drop test");
  REQUIRE(data["runs"].size() == 2);
  CHECK(data["runs"][0]["time"].size() == 61);
  CHECK(data["map"]["lanes"].size() == m.map.net.lanes.size());
  CHECK(data["map"]["junctions"].size() >= 4);  // every non-internal junction with an outline
  const std::vector<uint8_t> x = decode_base64(data["runs"][0]["b64"]["x"].get<std::string>());
  REQUIRE(x.size() == 2 * r.x.size());
  CHECK(std::memcmp(x.data(), r.x.data(), x.size()) == 0);
}

TEST_CASE("a page without runs, or with an empty run, is refused", "[unit][replay]") {
  const test::LoadedMap& m = test::loaded_map("lane_drop");
  std::ostringstream page;
  CHECK_THROWS_AS(write_replay_html(page, m.map.net, {"t", replay_kind_legend(), {}}), InputError);
  ReplayRecorder rec(m.map.net, "empty");
  CHECK_THROWS_WITH(write_replay_html(page, m.map.net, {"t", replay_kind_legend(), {&rec.run()}}),
                    Catch::Contains("recorded no frame"));
}
