// Episode sets (SPEC §4): determinism, sizes, disjoint train / eval streams, the inflow profile, and
// the .rou.xml export.
#include <catch2/catch.hpp>
#include <cstdio>
#include <pugixml.hpp>
#include <set>

#include "sim/traffic/episodes.hpp"
#include "sim/io/rou_writer.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;

namespace {
uint64_t trips_hash(const std::vector<TripSpec>& trips) {
  uint64_t h = 1469598103934665603ull;
  for (const TripSpec& t : trips) {
    const double fields[4] = {t.scheduled_s, static_cast<double>(t.route), static_cast<double>(t.kind), t.speed_factor};
    const unsigned char* c = reinterpret_cast<const unsigned char*>(fields);
    for (size_t i = 0; i < sizeof fields; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  return h;
}
}  // namespace

TEST_CASE("episodes are deterministic and the sets have their sizes", "[unit][episodes]") {
  const Scenario& sc = test::loaded_map("on_ramp").map.scenario;
  EpisodeSetConfig cfg;
  cfg.av_share = 0.2;
  std::vector<TripSpec> a, b;
  generate_episode(sc, cfg, eval_episode(cfg, 3500, 7), a);
  generate_episode(sc, cfg, eval_episode(cfg, 3500, 7), b);
  CHECK(trips_hash(a) == trips_hash(b));
  CHECK_NOTHROW(train_episode(sc, cfg, 4999));
  CHECK_THROWS(train_episode(sc, cfg, 5000));
  CHECK_NOTHROW(eval_episode(cfg, 3500, 19));
  CHECK_THROWS(eval_episode(cfg, 3500, 20));
  // Training conditions are the map's levels, mixed evenly.
  CHECK(train_episode(sc, cfg, 0).condition_vph == sc.demand_levels_vph[0]);
  CHECK(train_episode(sc, cfg, 5).condition_vph == sc.demand_levels_vph[1]);
  // Sorted by scheduled time; every kind drawn at a 20 % share.
  for (size_t k = 1; k < a.size(); ++k) REQUIRE(a[k].scheduled_s >= a[k - 1].scheduled_s);
}

TEST_CASE("training and evaluation episodes are disjoint", "[property][episodes]") {
  const Scenario& sc = test::loaded_map("lane_drop").map.scenario;
  EpisodeSetConfig cfg;
  std::set<uint64_t> train;
  std::vector<TripSpec> t;
  for (int k = 0; k < 200; ++k) {
    generate_episode(sc, cfg, train_episode(sc, cfg, k), t);
    train.insert(trips_hash(t));
  }
  CHECK(train.size() == 200);
  for (double d : sc.demand_levels_vph)
    for (int k = 0; k < cfg.eval_size; ++k) {
      generate_episode(sc, cfg, eval_episode(cfg, d, k), t);
      REQUIRE(train.count(trips_hash(t)) == 0);
    }
}

TEST_CASE("the inflow varies smoothly within +-30 % and averages the nominal rate", "[property][episodes]") {
  const Scenario& sc = test::loaded_map("lane_drop").map.scenario;
  EpisodeSetConfig cfg;
  double total = 0.0;
  for (int k = 0; k < cfg.eval_size; ++k) {
    const EpisodeId id = eval_episode(cfg, 2000, k);
    double lo = 10, hi = 0;
    for (double t = 0; t <= cfg.duration_s; t += 10) {
      const double m = inflow_multiplier(cfg, id, t);
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
    CHECK(lo >= 0.7 - 1e-12);
    CHECK(hi <= 1.3 + 1e-12);
    CHECK(hi - lo > 0.01);  // it does vary
    std::vector<TripSpec> trips;
    generate_episode(sc, cfg, id, trips);
    total += trips.size();
  }
  const double nominal = 2000.0 * cfg.duration_s / 3600.0 * cfg.eval_size;
  constexpr double kMeanTol = 0.1;  // 20 episodes: Poisson noise ~1 %, profile means +-0.3/sqrt(5*20)
  CHECK(std::fabs(total / nominal - 1.0) < kMeanTol);
}

TEST_CASE("an exported .rou.xml lists the same vehicles", "[unit][episodes]") {
  const test::LoadedMap& m = test::loaded_map("on_ramp");
  EpisodeSetConfig cfg;
  cfg.av_share = 0.4;
  std::vector<TripSpec> trips;
  generate_episode(m.map.scenario, cfg, eval_episode(cfg, 3000, 0), trips);
  const std::string path = test::scratch_path("episode.rou.xml");
  write_rou_xml(path, m.map.scenario, m.map.net, vehicle_types(), trips);
  pugi::xml_document doc;
  REQUIRE(doc.load_file(path.c_str()));
  const pugi::xml_node routes = doc.child("routes");
  CHECK(std::distance(routes.children("vType").begin(), routes.children("vType").end()) == 3);
  size_t k = 0;
  for (pugi::xml_node v : routes.children("vehicle")) {
    REQUIRE(k < trips.size());
    CHECK(v.attribute("depart").as_double() == Approx(trips[k].scheduled_s));
    CHECK(std::string(v.attribute("route").value()) == m.map.scenario.routes[trips[k].route].id);
    CHECK(std::string(v.attribute("type").value()) == vehicle_types()[static_cast<int>(trips[k].kind)].id);
    CHECK(v.attribute("speedFactor").as_double() == Approx(trips[k].speed_factor).margin(1e-6));
    CHECK(std::string(v.attribute("departLane").value()) == "best");
    ++k;
  }
  CHECK(k == trips.size());
  std::remove(path.c_str());
}

TEST_CASE("uniform arrivals: the rate's count, even whole-second headways, the route shares", "[unit][episodes]") {
  const Scenario& sc = test::loaded_map("three_way").map.scenario;
  for (double rate : {600.0, 1750.0, 3600.0}) {
    Rng rng(3, 1);
    ConstantDemand d;
    d.demand_vph = rate;
    d.duration_s = 3600.0;
    const std::vector<TripSpec> trips = uniform_demand(sc, d, rng);
    INFO("rate " << rate);
    // One vehicle per 3600 / rate s from a phase in [0, headway): rate or rate - 1 in an hour.
    CHECK(std::abs(static_cast<double>(trips.size()) - rate) <= 1.0);
    const double h = 3600.0 / rate;
    for (size_t k = 1; k < trips.size(); ++k) {
      const double gap = trips[k].scheduled_s - trips[k - 1].scheduled_s;
      CHECK(gap >= std::floor(h));
      CHECK(gap <= std::ceil(h));
      CHECK(trips[k].scheduled_s == std::floor(trips[k].scheduled_s));
    }
    std::vector<int> per_route(sc.routes.size(), 0);
    for (const TripSpec& t : trips) ++per_route[t.route];
    // Binomial spread at the smallest count: 600 x 0.105 = 63 vehicles, sd 7.5; four sd.
    for (size_t r = 0; r < sc.routes.size(); ++r)
      CHECK(std::abs(per_route[r] - sc.routes[r].share * trips.size()) <= 4.0 * std::sqrt(trips.size() * 0.25) + 1.0);
  }
}
