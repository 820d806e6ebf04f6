// SUMO network import: topology of the committed maps and rejection of what we do not model.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>

#include "sim/error.hpp"
#include "sim/net_reader.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/fastsim_test_" + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("lane_drop net: lanes, zipper links and their foes", "[unit][net]") {
  const Network& n = test::loaded_map("lane_drop").map.net;
  const int e4 = n.edge_index("e4"), e2 = n.edge_index("e2"), e1 = n.edge_index("e1");
  REQUIRE(e4 >= 0);
  CHECK(n.edges[e4].lanes.size() == 4);
  CHECK(n.edges[e2].lanes.size() == 2);
  CHECK(n.edges[e1].lanes.size() == 1);
  CHECK(n.lanes[n.lane_by_id.at("e4_0")].length_m == Approx(396.0));
  CHECK(n.lanes[n.lane_by_id.at("e4_1")].right == n.lane_by_id.at("e4_0"));
  CHECK(n.lanes[n.lane_by_id.at("e4_0")].left == n.lane_by_id.at("e4_1"));
  // e4_0 and e4_1 merge into e2_0 through zipper links that are each other's only foe.
  const int l0 = n.link_towards(n.lane_by_id.at("e4_0"), e2), l1 = n.link_towards(n.lane_by_id.at("e4_1"), e2);
  REQUIRE(l0 >= 0);
  REQUIRE(l1 >= 0);
  CHECK(n.links[l0].state == LinkState::Zipper);
  REQUIRE(n.links[l0].foes.size() == 1);
  CHECK(n.links[l0].foes[0] == l1);
  CHECK(n.links[l1].foes[0] == l0);
  CHECK(n.lanes[n.links[l0].next_lane].internal);
  // Lanes 2 and 3 pair up separately.
  const int l2 = n.link_towards(n.lane_by_id.at("e4_2"), e2);
  CHECK(n.links[l2].foes[0] == n.link_towards(n.lane_by_id.at("e4_3"), e2));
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
<junction id="J1" type="traffic_light" x="10" y="0" incLanes="a_0" intLanes=""/></net>)");
  CHECK_THROWS_WITH(read_net_xml(tls), Catch::Contains("traffic light"));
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
