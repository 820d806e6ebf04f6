// IDM and Euler braking against values worked out by hand from SUMO's formulas.
#include <catch2/catch.hpp>
#include <cmath>

#include "sim/models/braking.hpp"
#include "sim/models/car_following.hpp"
#include "sim/models/idm.hpp"
#include "sim/common/rng.hpp"

using namespace fastsim;

namespace {
constexpr double kClosedForm = 1e-9;  // the formula evaluated exactly as written
constexpr double kHand = 1e-3;        // hand arithmetic carried to four digits
}  // namespace

TEST_CASE("IDM on a free road accelerates by accel per second from rest", "[unit][idm]") {
  const IdmParams p;  // a = 2.6, b = 4.5, T = 1, s0 = 2.5, 0.25 s sub-steps
  // Sub-step speeds 0.65, 1.30, 1.95, 2.60 less (v/30)^4 terms below 2e-5 of a: 2.6 - 2.6*(1.95/30)^4/4 ~ 2.59999.
  CHECK(idm_free_speed(p, 0.0, 30.0, 1.0) == Approx(2.6).margin(kHand));
  // At the desired speed the free road keeps it.
  CHECK(idm_free_speed(p, 30.0, 30.0, 1.0) == Approx(30.0).margin(kClosedForm));
  // Above the desired speed it brakes: 35 -> acc = 2.6 (1 - (35/30)^4) = -2.2168 in the first sub-step.
  CHECK(idm_free_speed(p, 35.0, 30.0, 1.0) < 35.0 - 1.0);
}

TEST_CASE("IDM steady following keeps the equilibrium gap", "[unit][idm]") {
  const IdmParams p;
  // v = vL = 20, v0 = 30: s* = 2.5 + 20 = 22.5; a = 0 when (s*/s)^2 = 1 - (2/3)^4 = 0.802469, s = 25.1170.
  const double s_eq = 22.5 / std::sqrt(1.0 - std::pow(20.0 / 30.0, 4));
  CHECK(s_eq == Approx(25.1170).margin(kHand));
  CHECK(idm_accel(p, 20.0, 20.0, s_eq, 30.0) == Approx(0.0).margin(kClosedForm));
  CHECK(idm_next_speed(p, 20.0, 20.0, s_eq, 30.0, 1.0) == Approx(20.0).margin(1e-9));
}

TEST_CASE("IDM approaching a standing leader brakes as the formula says", "[unit][idm]") {
  IdmParams p;
  p.stepping_s = 1.0;  // one evaluation per step so the value is checkable by hand
  // v = 10, vL = 0, gap 20, v0 = 30: 2 sqrt(2.6*4.5) = 6.8411; s* = 2.5 + 10 + 100/6.8411 = 27.1177;
  // acc = 2.6 (1 - 0.012346 - (27.1177/20)^2) = 2.6 (1 - 0.012346 - 1.838426) = -2.21201; v' = 7.78799.
  CHECK(idm_next_speed(p, 10.0, 0.0, 20.0, 30.0, 1.0) == Approx(7.78799).margin(kHand));
  // With SUMO's 0.25 s sub-steps the speed falls faster (the gap shrinks within the step).
  const IdmParams sumo;
  const double v_sub = idm_next_speed(sumo, 10.0, 0.0, 20.0, 30.0, 1.0);
  CHECK(v_sub < 10.0);
  CHECK(v_sub >= 0.0);
}

TEST_CASE("IDM stops at a lane end without passing it", "[unit][idm]") {
  const IdmParams p;
  double v = 15.0, pos = 0.0;
  const double end = 80.0;
  for (int t = 0; t < 120; ++t) {
    v = idm_stop_speed(p, v, end - pos, 30.0, 1.0);
    REQUIRE(v >= 0.0);
    pos += v;
    REQUIRE(pos <= end + 1e-9);
  }
  constexpr double kStopReach_m = 0.5;  // IDM creeps towards the line; SUMO's Euler fallback closes the rest
  CHECK(pos > end - kStopReach_m);
  CHECK(v < 0.01);
}

TEST_CASE("IDM never returns a negative speed", "[property][idm]") {
  const IdmParams p;
  Rng rng(42);
  for (int k = 0; k < 10000; ++k) {
    const double v = 40.0 * rng.uniform(), vl = 40.0 * rng.uniform(), gap = 100.0 * rng.uniform() - 5.0;
    REQUIRE(idm_next_speed(p, v, vl, gap, 30.0, 1.0) >= 0.0);
    REQUIRE(idm_stop_speed(p, v, gap, 30.0, 1.0) >= 0.0);
  }
}

TEST_CASE("Euler braking matches SUMO's worked example", "[unit][braking]") {
  // SUMO notes: g = 10, b = 4.5, dt = t = 1 gives vstop = 7.25.
  CHECK(safe_stop_speed_euler(10.0 + 0.001, 4.5, 1.0, 1.0) == Approx(7.25).margin(kHand));
  // brakeGap(27.78, 4.5, tau 1): n = 6, 6*27.78 - 4.5*21 + 27.78 = 99.9 + 27.78.
  CHECK(brake_gap_euler(27.78, 4.5, 1.0, 1.0) == Approx(6 * 27.78 - 4.5 * 21 + 27.78).margin(kClosedForm));
}

TEST_CASE("secure gap and insertion speed are inverse", "[unit][idm]") {
  const IdmParams p;
  // secureGap(20, 15) = 20*1 + 20*5/6.84105 = 34.6176.
  CHECK(idm_secure_gap(p, 20.0, 15.0) == Approx(34.6176).margin(kHand));
  CHECK(idm_insertion_speed(p, idm_secure_gap(p, 20.0, 15.0), 15.0) == Approx(20.0).margin(1e-9));
}

TEST_CASE("batched IDM integrations equal the scalar ones bit for bit", "[unit][idm]") {
  // The batch runs the scalar operations in the same order as vectors; any reordering would show here.
  // FollowBatch pads a partial batch: every fill level is checked through it as well.
  Rng rng(7, 1);
  const IdmParams p;
  VehicleType type;
  type.car_follow = CarFollowModel::Idm;
  for (double dt : {1.0, 0.5, 0.25, 0.1}) {
    const IdmStepConstants k = idm_step_constants(p, dt);
    const CarFollowParams c = car_follow_params(type, dt);
    for (int trial = 0; trial < 2000; ++trial) {
      const int n = 1 + trial % kIdmBatch;
      double v[kIdmBatch], vl[kIdmBatch], gap[kIdmBatch], v0[kIdmBatch], out[kIdmBatch], out_batch[kFollowBatch];
      FollowBatch batch;
      for (int j = 0; j < kIdmBatch; ++j) {
        v[j] = 35.0 * rng.uniform();
        vl[j] = 35.0 * rng.uniform();
        // Gaps from overlapping (negative) to far, and the free road.
        gap[j] = rng.uniform() < 0.1 ? kFreeRoadGap : 120.0 * rng.uniform() - 2.0;
        v0[j] = rng.uniform() < 0.05 ? 0.0 : 30.0 * rng.uniform();
        if (j < n) batch.add(v[j], vl[j], type.decel_mps2, gap[j], v0[j]);
      }
      idm_next_speeds(p, k, v, vl, gap, v0, out);
      batch.run(c, dt, out_batch);
      for (int j = 0; j < kIdmBatch; ++j) {
        INFO("dt " << dt << " v " << v[j] << " vL " << vl[j] << " gap " << gap[j] << " v0 " << v0[j]);
        REQUIRE(out[j] == idm_next_speed(p, v[j], vl[j], gap[j], v0[j], dt));
        if (j < n) REQUIRE(out_batch[j] == out[j]);
      }
    }
  }
}
