// SUMO network import: topology of the committed maps and rejection of what we do not model.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>

#include "sim/common/error.hpp"
#include "sim/net/net_reader.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = test::scratch_path(name);
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("lane_drop net: Flow's lanes, lengths, zipper links and their foes", "[unit][net]") {
  const Network& n = test::loaded_map("lane_drop").map.net;
  const int e1 = n.edge_index("1"), e3 = n.edge_index("3"), e4 = n.edge_index("4"), e5 = n.edge_index("5");
  REQUIRE(e1 >= 0);
  REQUIRE(e3 >= 0);
  CHECK(n.edges[e1].lanes.size() == 4);
  CHECK(n.edges[e3].lanes.size() == 4);
  CHECK(n.edges[e4].lanes.size() == 2);
  CHECK(n.edges[e5].lanes.size() == 1);
  // Flow's lengths (the `length` attributes, not the geometry the zipper radii shorten).
  constexpr double kLengthTol = 0.01;  // netconvert writes two decimals
  CHECK(n.lanes[n.lane_by_id.at("1_0")].length_m == Approx(100.0).margin(kLengthTol));
  CHECK(n.lanes[n.lane_by_id.at("2_0")].length_m == Approx(310.0).margin(kLengthTol));
  CHECK(n.lanes[n.lane_by_id.at("3_0")].length_m == Approx(140.0).margin(kLengthTol));
  CHECK(n.lanes[n.lane_by_id.at("4_0")].length_m == Approx(280.0).margin(kLengthTol));
  CHECK(n.lanes[n.lane_by_id.at("5_0")].length_m == Approx(155.0).margin(kLengthTol));
  CHECK(n.lanes[n.lane_by_id.at("5_0")].speed_mps == Approx(23.0));
  CHECK(n.lanes[n.lane_by_id.at("3_1")].right == n.lane_by_id.at("3_0"));
  CHECK(n.lanes[n.lane_by_id.at("3_0")].left == n.lane_by_id.at("3_1"));
  // Lanes 3_0 and 3_1 merge into 4_0 through zipper links that are each other's only foe (i -> i / 2).
  const int l0 = n.link_towards(n.lane_by_id.at("3_0"), e4), l1 = n.link_towards(n.lane_by_id.at("3_1"), e4);
  REQUIRE(l0 >= 0);
  REQUIRE(l1 >= 0);
  CHECK(n.links[l0].state == LinkState::Zipper);
  REQUIRE(n.links[l0].foes.size() == 1);
  CHECK(n.links[l0].foes[0] == l1);
  CHECK(n.links[l1].foes[0] == l0);
  CHECK(n.lanes[n.links[l0].next_lane].internal);
  // Lanes 2 and 3 pair up separately, and edge 4's two lanes merge into edge 5.
  const int l2 = n.link_towards(n.lane_by_id.at("3_2"), e4);
  CHECK(n.links[l2].foes[0] == n.link_towards(n.lane_by_id.at("3_3"), e4));
  const int m0 = n.link_towards(n.lane_by_id.at("4_0"), e5), m1 = n.link_towards(n.lane_by_id.at("4_1"), e5);
  REQUIRE(m0 >= 0);
  CHECK(n.links[m0].state == LinkState::Zipper);
  CHECK(n.links[m0].foes[0] == m1);
  // The nodes before the merges are plain pass-throughs: no foes.
  const int p0 = n.link_towards(n.lane_by_id.at("2_0"), e3);
  REQUIRE(p0 >= 0);
  CHECK(n.links[p0].foes.empty());
}

TEST_CASE("on_ramp net: the acceleration lane is a dead end", "[unit][net]") {
  const test::LoadedMap& m = test::loaded_map("on_ramp");
  const Network& n = m.map.net;
  const int acc = n.lane_by_id.at("merge_0");
  CHECK(n.lanes[acc].acceleration);
  CHECK(n.lanes[acc].links.empty());
  const int ramp = test::route_index(*test::empty_world("on_ramp"), "ramp");
  CHECK(m.routes.step(ramp, acc).next_lane == kRouteDeadEnd);
  CHECK(m.routes.step(ramp, n.lane_by_id.at("merge_1")).next_lane >= 0);
}

TEST_CASE("malformed and unsupported networks are rejected with the file named", "[unit][net]") {
  CHECK_THROWS_WITH(read_net_xml("/nonexistent/x.net.xml"), Catch::Contains("/nonexistent/x.net.xml: cannot open"));
  const std::string broken = write_temp("broken.net.xml", "<net><edge id='a'><lane id='a_0'");
  CHECK_THROWS_WITH(read_net_xml(broken), Catch::Contains("malformed XML"));
  const std::string tls = write_temp(
      "tls.net.xml",
      R"(<net><edge id="a" from="J0" to="J1"><lane id="a_0" index="0" speed="10" length="10" shape="0,0 10,0"/></edge>
<junction id="J0" type="dead_end" x="0" y="0" incLanes="" intLanes=""/>
<junction id="J1" type="traffic_light_unregulated" x="10" y="0" incLanes="a_0" intLanes=""/></net>)");
  CHECK_THROWS_WITH(read_net_xml(tls), Catch::Contains("is a traffic light of type 'traffic_light_unregulated'"));
  const std::string shape =
      write_temp("shape.net.xml",
                 R"(<net><edge id="a"><lane id="a_0" index="0" speed="10" length="10" shape="0,0 x,1"/></edge></net>)");
  CHECK_THROWS_WITH(read_net_xml(shape), Catch::Contains("malformed shape point"));
  const std::string minor = write_temp("equal.net.xml", R"(<net>
<edge id=":J_0" function="internal"><lane id=":J_0_0" index="0" speed="10" length="5" shape="10,0 15,0"/></edge>
<edge id="a" from="J0" to="J"><lane id="a_0" index="0" speed="10" length="10" shape="0,0 10,0"/></edge>
<edge id="b" from="J" to="J2"><lane id="b_0" index="0" speed="10" length="10" shape="15,0 25,0"/></edge>
<junction id="J0" type="dead_end" x="0" y="0" incLanes="" intLanes=""/>
<junction id="J" type="priority" x="10" y="0" incLanes="a_0" intLanes=":J_0_0"><request index="0" response="0" foes="0" cont="0"/></junction>
<junction id="J2" type="dead_end" x="25" y="0" incLanes="b_0" intLanes=""/>
<connection from="a" to="b" fromLane="0" toLane="0" via=":J_0_0" dir="s" state="="/>
<connection from=":J_0" to="b" fromLane="0" toLane="0" dir="s" state="M"/></net>)");
  CHECK_THROWS_WITH(read_net_xml(minor), Catch::Contains("link state '='"));  // right-before-left: not modelled
  CHECK_THROWS_AS(read_net_xml(minor), InputError);
}

// The junction rules find an internal lane's link through it: one connection per internal lane, as
// netconvert builds them (a fuzzed net with a dangling internal lane once indexed links[-1]).
TEST_CASE("an internal lane must be the via of exactly one connection", "[unit][net]") {
  const std::string head = R"(<net>
<edge id=":J_0" function="internal"><lane id=":J_0_0" index="0" speed="10" length="5" shape="10,0 15,0"/></edge>
<edge id="a" from="J0" to="J"><lane id="a_0" index="0" speed="10" length="10" shape="0,0 10,0"/><lane id="a_1" index="1" speed="10" length="10" shape="0,3 10,3"/></edge>
<edge id="b" from="J" to="J2"><lane id="b_0" index="0" speed="10" length="10" shape="15,0 25,0"/></edge>
<junction id="J0" type="dead_end" x="0" y="0" incLanes="" intLanes=""/>
<junction id="J" type="priority" x="10" y="0" incLanes="a_0 a_1" intLanes=":J_0_0"><request index="0" response="0" foes="0" cont="0"/></junction>
<junction id="J2" type="dead_end" x="25" y="0" incLanes="b_0" intLanes=""/>
)";
  const std::string exit_link = R"(<connection from=":J_0" to="b" fromLane="0" toLane="0" dir="s" state="M"/>)";
  const std::string entry0 = R"(<connection from="a" to="b" fromLane="0" toLane="0" via=":J_0_0" dir="s" state="M"/>)";
  const std::string entry1 = R"(<connection from="a" to="b" fromLane="1" toLane="0" via=":J_0_0" dir="s" state="M"/>)";
  CHECK_NOTHROW(read_net_xml(write_temp("one_via.net.xml", head + entry0 + exit_link + "</net>")));
  CHECK_THROWS_WITH(read_net_xml(write_temp("no_via.net.xml", head + exit_link + "</net>")),
                    Catch::Contains("no_via.net.xml: internal lane ':J_0_0' is the via of no connection"));
  CHECK_THROWS_WITH(read_net_xml(write_temp("two_vias.net.xml", head + entry0 + entry1 + exit_link + "</net>")),
                    Catch::Contains("internal lane ':J_0_0' is the via of two connections"));
}
