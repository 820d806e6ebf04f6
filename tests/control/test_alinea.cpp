// ALINEA's law on hand values, its realisation as a signal cycle, and the meter on the lane drop (the
// light it sets, the induction loops it reads).
#include <catch2/catch.hpp>

#include "control/alinea.hpp"
#include "control/meter.hpp"
#include "sim/common/error.hpp"
#include "sim/metrics/induction_loop.hpp"
#include "sim/step/step.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::control;

namespace {

AlineaParams hand_params() {
  AlineaParams p;
  p.gain_vph = 100.0;
  p.target_occupancy_pct = 6.5;
  p.green_s = 1.0;
  p.yellow_s = 0.0;
  p.released_per_green = 4.0;
  p.min_cycle_s = 6.0;
  p.max_cycle_s = 20.0;
  p.initial_rate_vph = 1800.0;  // 4 vehicles per 8 s
  return p;
}

}  // namespace

TEST_CASE("ALINEA: the rate follows r(k) = r(k-1) + K_R (o_target - o(k)) and sets the cycle", "[unit][alinea]") {
  Alinea a(hand_params());
  CHECK(a.rate_vph() == Approx(1800.0));
  CHECK(a.cycle_s() == Approx(8.0));
  CHECK(a.light(0.0) == MeterLight::Green);
  for (double t = 1.0; t < 8.0; t += 1.0) CHECK(a.light(t) == MeterLight::Red);
  // Eight steps at 10 % occupancy: r = 1800 + 100 (6.5 - 10) = 1450 veh/h, cycle 4 * 3600 / 1450 = 9.93 s.
  for (int k = 0; k < 8; ++k) a.observe(10.0, 1.0);
  CHECK(a.last_cycle_occupancy_pct() == Approx(10.0));
  CHECK(a.rate_vph() == Approx(1450.0));
  CHECK(a.cycle_s() == Approx(4.0 * 3600.0 / 1450.0));
  CHECK(a.light(8.0) == MeterLight::Green);
  CHECK(a.light(9.0) == MeterLight::Red);
  // The cycle ends at the step nearest its length: 10 s, so the next green is at t = 18.
  for (int k = 0; k < 9; ++k) a.observe(2.0, 1.0);
  CHECK(a.rate_vph() == Approx(1450.0));  // not yet updated at t = 17
  a.observe(4.0, 1.0);
  // Mean occupancy of the cycle (9 x 2 % + 4 %) / 10 = 2.2 %: r = 1450 + 100 * 4.3 = 1880.
  CHECK(a.last_cycle_occupancy_pct() == Approx(2.2));
  CHECK(a.rate_vph() == Approx(1880.0));
  CHECK(a.light(18.0) == MeterLight::Green);
  CHECK(a.light(19.0) == MeterLight::Red);
}

TEST_CASE("ALINEA: the rate stays within what the cycle bounds can realise", "[unit][alinea]") {
  Alinea a(hand_params());
  for (int k = 0; k < 8; ++k) a.observe(100.0, 1.0);  // jammed: r would be 1800 - 9350
  CHECK(a.rate_vph() == Approx(a.min_rate_vph()));
  CHECK(a.min_rate_vph() == Approx(4.0 * 3600.0 / 20.0));
  CHECK(a.cycle_s() == Approx(20.0));
  a.reset();
  for (int k = 0; k < 8; ++k) a.observe(0.0, 1.0);  // empty: r would be 1800 + 650
  CHECK(a.rate_vph() == Approx(2400.0));
  CHECK(a.cycle_s() == Approx(6.0));
}

TEST_CASE("ALINEA: yellow follows the green, a zero gain is a fixed-rate meter", "[unit][alinea]") {
  AlineaParams p = hand_params();
  p.yellow_s = 2.0;
  p.gain_vph = 0.0;
  Alinea a(p);
  CHECK(a.light(0.0) == MeterLight::Green);
  CHECK(a.light(1.0) == MeterLight::Yellow);
  CHECK(a.light(2.0) == MeterLight::Yellow);
  CHECK(a.light(3.0) == MeterLight::Red);
  for (int k = 0; k < 8; ++k) a.observe(50.0, 1.0);
  CHECK(a.rate_vph() == Approx(1800.0));
}

TEST_CASE("ALINEA: bad parameters are named", "[unit][alinea]") {
  AlineaParams p = hand_params();
  p.min_cycle_s = 0.5;  // shorter than the green
  CHECK(std::string(alinea_params_problem(p)).find("cycle bounds") != std::string::npos);
  CHECK_THROWS_AS(Alinea(p), std::invalid_argument);
  p = hand_params();
  p.target_occupancy_pct = 0.0;
  CHECK(*alinea_params_problem(p) != '\0');
  CHECK(*alinea_params_problem(hand_params()) == '\0');
}

TEST_CASE("induction loop: occupancy as SUMO 1.15's getLastStepOccupancy reads it", "[unit][alinea]") {
  auto w = test::empty_world("lane_drop", test::idm_config());
  const InductionLoop loop = make_induction_loop(w->net, "5_0", 50.0, 1.0, "test");
  const int route = test::route_index(*w, "through");
  // Front at 42 m, 10 m/s on a free lane: after the step at about 52 m, having reached 50 m at about 0.8 s.
  w->spawn_vehicle(route, VehicleKind::Human, test::lane_index(*w, "5_0"), 42.0, 10.0);
  // IDM accelerates a little during the step; the covered time follows the new speed.
  step(*w);
  const int i = w->lane_vehicles[test::lane_index(*w, "5_0")].front();
  const double v = w->speed_mps[i], f1 = w->pos_m[i], f0 = f1 - v;
  const LoopReading r1 = read_induction_loop(*w, loop);
  CHECK(r1.entered == 1);
  CHECK(r1.occupancy_pct == Approx(100.0 * (f1 - 50.0) / v));
  CHECK(f0 < 50.0);
  step(*w);
  const LoopReading r2 = read_induction_loop(*w, loop);
  CHECK(r2.entered == 0);
  // Its back left the point during this step (it was at ~57 m), but it entered in the step before: SUMO
  // counts a vehicle that has left only in the step it entered (MSInductLoop::getOccupancy), so its
  // remaining ~0.3 s on the point are not in this step's occupancy.
  CHECK(w->pos_m[i] - 5.0 > 50.0);
  CHECK(r2.occupancy_pct == 0.0);
  CHECK_THROWS_AS(make_induction_loop(w->net, "5_0", 150.0, 1.0, "test"), InputError);
  CHECK_THROWS_AS(make_induction_loop(w->net, "nope", 10.0, 1.0, "test"), InputError);
}

TEST_CASE("induction loop: a vehicle crossing within one step covers the point for length / speed", "[unit][alinea]") {
  auto w = test::empty_world("lane_drop", test::idm_config());
  const InductionLoop loop = make_induction_loop(w->net, "5_0", 50.0, 1.0, "test");
  // Front at 35 m, 22 m/s: during the step its front and then its back pass 50 m (front at ~57 m).
  w->spawn_vehicle(test::route_index(*w, "through"), VehicleKind::Human, test::lane_index(*w, "5_0"), 35.0, 22.0);
  step(*w);
  const int i = w->lane_vehicles[test::lane_index(*w, "5_0")].front();
  const double v = w->speed_mps[i], f1 = w->pos_m[i], f0 = f1 - v;
  REQUIRE(f0 < 50.0);
  REQUIRE(f1 - 5.0 > 50.0);  // entered and left within the step
  const LoopReading r = read_induction_loop(*w, loop);
  CHECK(r.entered == 1);
  CHECK(r.occupancy_pct == Approx(100.0 * 5.0 / v));  // a 5 m vehicle at v: 5 / v of the 1 s step
}

TEST_CASE("ALINEA meter: the lane drop's light shows the law's signal on all four links", "[sim][alinea]") {
  const test::LoadedMap& lm = test::loaded_map("lane_drop");
  World w(lm.map.net, lm.map.scenario, lm.routes);
  AlineaParams p = hand_params();
  p.gain_vph = 0.0;  // fixed cycle of 8 s
  AlineaMeter meter(lm.map, p, 1.0);
  meter.reset();
  const int tl = lm.map.net.traffic_light_index("3");
  for (int t = 0; t < 24; ++t) {
    meter.before_step(w);
    CHECK(w.signal_state[tl] == (t % 8 == 0 ? "GGGG" : "rrrr"));
    step(w);
    meter.after_step(w);
  }
  CHECK_THROWS_AS(AlineaMeter(test::loaded_map("on_ramp").map, p, 1.0), InputError);  // no meter there
  CHECK_THROWS_AS(AlineaMeter(lm.map, p, 1.0, "4", 275.0), InputError);               // too close to the end
}
