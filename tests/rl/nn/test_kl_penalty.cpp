// The KL penalty kl_coef sum_i KL(q_i || pi_i) of the PPO loss: its value by hand, zero at the
// reference, and its gradient through the network against finite differences.
#include <catch2/catch.hpp>
#include <cmath>

#include "rl/nn/ppo_loss.hpp"
#include "tests/rl/nn/nn_test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::nn;
using test::finite_difference;
using test::grad_close;
using test::kFdEps;
using test::RandomSample;
using test::small;

namespace {

// The first allowed action of each activated slot, and log-probabilities of a reference that is not the
// network's: q proportional to 1, 2, 3, ... over each slot's allowed actions.
struct Targets {
  std::vector<int32_t> actions;
  std::vector<double> old_av;
  std::vector<float> ref;
};

Targets targets_of(const RandomSample& rs) {
  Targets t{std::vector<int32_t>(rs.N, -1), std::vector<double>(rs.N, std::log(0.2)),
            std::vector<float>(static_cast<size_t>(rs.N) * 6, -INFINITY)};
  for (int k = 0; k < rs.N; ++k) {
    double z = 0.0;
    for (int a = 0; a < 6; ++a)
      if (rs.action_mask[k * 6 + a] > 0) z += a + 1;
    for (int a = 0; a < 6; ++a)
      if (rs.action_mask[k * 6 + a] > 0) {
        if (t.actions[k] < 0) t.actions[k] = a;
        t.ref[k * 6 + a] = static_cast<float>(std::log((a + 1) / z));
      }
  }
  return t;
}

}  // namespace

TEST_CASE("the KL penalty by hand: KL(q || pi) over the allowed actions, and 0 at the reference", "[unit][nn][ppo]") {
  constexpr double kTol = 1e-6;  // the reference is stored as float log-probabilities
  // One AV, actions 0, 2 and 5 allowed: pi = (0.5, 0.25, 0.25), q = (0.2, 0.3, 0.5).
  const float mask[6] = {1, 0, 1, 0, 0, 1};
  SampleCache<double> c;
  c.query_slot = {0};
  SampleView s;
  s.action_mask = mask;
  Mat<double> lp(1, 6);
  lp.setConstant(-INFINITY);
  lp(0, 0) = std::log(0.5);
  lp(0, 2) = std::log(0.25);
  lp(0, 5) = std::log(0.25);
  float ref[6] = {std::log(0.2f), -INFINITY, std::log(0.3f), -INFINITY, -INFINITY, std::log(0.5f)};
  Mat<double> d(1, 6);
  d.setZero();
  const double kl = reference_kl(c, s, ref, lp, 6, 2.0, &d);
  const double expected = 0.2 * std::log(0.2 / 0.5) + 0.3 * std::log(0.3 / 0.25) + 0.5 * std::log(0.5 / 0.25);
  CHECK(kl == Approx(expected).margin(kTol));
  // d/dlogit_a = scale (pi_a - q_a); nothing for the actions the AV may not take.
  CHECK(d(0, 0) == Approx(2.0 * (0.5 - 0.2)).margin(kTol));
  CHECK(d(0, 2) == Approx(2.0 * (0.25 - 0.3)).margin(kTol));
  CHECK(d(0, 5) == Approx(2.0 * (0.25 - 0.5)).margin(kTol));
  CHECK(d(0, 1) == 0.0);
  // At the reference the penalty and its gradient vanish.
  for (int a : {0, 2, 5}) lp(0, a) = ref[a];
  d.setZero();
  CHECK(std::fabs(reference_kl(c, s, ref, lp, 6, 2.0, &d)) < kTol);
  CHECK(d.cwiseAbs().maxCoeff() < kTol);
}

TEST_CASE("PPO loss with a KL penalty: exactly c_kl KL added, its gradient matches finite differences",
          "[gradcheck][nn][ppo]") {
  ActorCritic<double> model(small(ActorVariant::DVC));
  std::vector<double> p(model.num_params());
  model.init(p.data(), 11);
  const std::vector<RandomSample> batch = {RandomSample(10, 4, 7, 3, 71), RandomSample(10, 4, 6, 2, 72)};
  std::vector<Targets> t;
  for (const RandomSample& rs : batch) t.push_back(targets_of(rs));
  PpoCoefficients k;
  k.entropy_coef = 0.02;
  k.kl_coef = 0.7;
  std::vector<PpoTarget> targets;
  for (size_t b = 0; b < batch.size(); ++b)
    targets.push_back({t[b].actions.data(), 3 * std::log(0.2), b == 0 ? 0.8 : -0.5, 0.2, t[b].old_av.data(), nullptr,
                       t[b].ref.data()});
  auto total_loss = [&](const PpoCoefficients& coef) {
    double l = 0.0;
    for (size_t b = 0; b < batch.size(); ++b) {
      SampleCache<double> c;
      model.forward(p.data(), batch[b].view(), c);
      l += ppo_loss<double>(c, batch[b].view(), targets[b], coef, 6, 0.4, 0.5, nullptr, nullptr);
    }
    return l;
  };
  // The penalty adds 0.4 * 0.7 * sum KL to the loss (KL > 0: the reference is not the network's policy).
  PpoCoefficients none = k;
  none.kl_coef = 0.0;
  double kl_sum = 0.0;
  for (size_t b = 0; b < batch.size(); ++b) {
    SampleCache<double> c;
    model.forward(p.data(), batch[b].view(), c);
    PpoTerms terms;
    ppo_loss<double>(c, batch[b].view(), targets[b], k, 6, 0.4, 0.5, nullptr, nullptr, &terms);
    kl_sum += terms.kl_ref;
  }
  REQUIRE(kl_sum > 0.01);
  CHECK(total_loss(k) - total_loss(none) == Approx(0.4 * 0.7 * kl_sum).epsilon(1e-12));
  std::vector<double> g(model.num_params(), 0.0);
  for (size_t b = 0; b < batch.size(); ++b) {
    SampleCache<double> c;
    model.forward(p.data(), batch[b].view(), c);
    Mat<double> dlogits;
    double dv = 0.0;
    ppo_loss<double>(c, batch[b].view(), targets[b], k, 6, 0.4, 0.5, &dlogits, &dv);
    model.backward(p.data(), g.data(), batch[b].view(), c, dlogits, dv);
  }
  for (size_t i = 0; i < p.size(); ++i) {
    const double num = finite_difference([&] { return total_loss(k); }, p[i], kFdEps);
    INFO("parameter " << i << " analytic " << g[i] << " numeric " << num);
    REQUIRE(grad_close(g[i], num));
  }
}
