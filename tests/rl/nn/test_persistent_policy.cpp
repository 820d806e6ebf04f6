// Persistent exploration: the mixture persist [a == prev] + (1 - persist) pi(a) that the trainer samples
// when an AV may keep its previous action; its log-probability by hand, the PPO loss's gradient through
// it against finite differences, and the sampler's frequencies against the mixture.
#include <catch2/catch.hpp>
#include <cmath>

#include "rl/nn/ppo_loss.hpp"
#include "rl/ppo/policy.hpp"
#include "tests/rl/nn/nn_test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::nn;
using test::finite_difference;
using test::grad_close;
using test::kFdEps;
using test::RandomSample;
using test::small;

TEST_CASE("persistent log-probability: the mixture by hand", "[unit][nn][ppo]") {
  constexpr double kTol = 1e-12;  // closed form
  double w = 0.0;
  // pi(a) = 0.2, persist 0.5, a is the previous action: log(0.5 + 0.5 * 0.2), weight 0.1 / 0.6.
  CHECK(persistent_log_prob(std::log(0.2), 3, 3, 0.5, &w) == Approx(std::log(0.6)).margin(kTol));
  CHECK(w == Approx(0.1 / 0.6).margin(kTol));
  // Another action than the previous one: only the sampled branch, log(0.5 * 0.2), weight 1.
  CHECK(persistent_log_prob(std::log(0.2), 2, 3, 0.5, &w) == Approx(std::log(0.1)).margin(kTol));
  CHECK(w == Approx(1.0).margin(kTol));
  // No previous decision, or no persistence: the policy's own.
  CHECK(persistent_log_prob(std::log(0.2), 3, -1, 0.5, &w) == Approx(std::log(0.2)).margin(kTol));
  CHECK(persistent_log_prob(std::log(0.2), 3, 3, 0.0, &w) == Approx(std::log(0.2)).margin(kTol));
  CHECK(w == 1.0);
}

TEST_CASE("PPO loss through the persistent mixture matches finite differences", "[gradcheck][nn][ppo]") {
  ActorCritic<double> model(small(ActorVariant::DVC));
  std::vector<double> p(model.num_params());
  model.init(p.data(), 9);
  const std::vector<RandomSample> batch = {RandomSample(10, 4, 7, 3, 51), RandomSample(10, 4, 6, 2, 52)};
  std::vector<std::vector<int32_t>> actions, prev;
  std::vector<std::vector<double>> old_av(batch.size());
  for (const RandomSample& rs : batch) {
    std::vector<int32_t> a(rs.N, -1), q(rs.N, -1);
    for (int k = 0; k < rs.N; ++k) {
      std::vector<int> allowed;
      for (int x = 0; x < 6; ++x)
        if (rs.action_mask[k * 6 + x] > 0) allowed.push_back(x);
      if (allowed.empty()) continue;
      a[k] = allowed.back();
      // Slot 0 repeats its previous action, slot 1 changed, slot 2 did not decide before.
      q[k] = k % 3 == 0 ? a[k] : k % 3 == 1 ? allowed.front() : -1;
    }
    actions.push_back(a);
    prev.push_back(q);
  }
  PpoCoefficients k;
  k.persist = 0.6;
  k.entropy_coef = 0.02;
  std::vector<PpoTarget> targets;
  int repeated = 0;
  for (size_t b = 0; b < batch.size(); ++b) {
    SampleCache<double> c;
    model.forward(p.data(), batch[b].view(), c);
    double logp, ent;
    Mat<double> lp;
    joint_logp_entropy(c, batch[b].view(), actions[b].data(), 6, &logp, &ent, &lp);
    old_av[b].assign(batch[b].N, 0.0);
    double joint = 0.0;
    for (size_t i = 0; i < c.query_slot.size(); ++i) {
      const int slot = c.query_slot[i];
      double w;
      // Old log-probabilities a little off the current mixture's: both branches of the clip are used.
      old_av[b][slot] = persistent_log_prob(lp(i, actions[b][slot]), actions[b][slot], prev[b][slot], k.persist, &w) +
                        (slot % 2 ? 0.05 : -0.4);
      joint += old_av[b][slot];
      repeated += prev[b][slot] == actions[b][slot];
    }
    targets.push_back({actions[b].data(), joint, b == 0 ? 1.1 : -0.7, 0.3, old_av[b].data(), prev[b].data()});
  }
  REQUIRE(repeated > 0);
  auto total_loss = [&]() {
    double l = 0.0;
    for (size_t b = 0; b < batch.size(); ++b) {
      SampleCache<double> c;
      model.forward(p.data(), batch[b].view(), c);
      l += ppo_loss<double>(c, batch[b].view(), targets[b], k, 6, 0.4, 0.5, nullptr, nullptr);
    }
    return l;
  };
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
    const double num = finite_difference(total_loss, p[i], kFdEps);
    INFO("parameter " << i << " analytic " << g[i] << " numeric " << num);
    REQUIRE(grad_close(g[i], num));
  }
}

TEST_CASE("the persistent sampler keeps the previous action as often as the mixture says", "[property][nn][ppo]") {
  ActorCritic<float> model(small(ActorVariant::DVC));
  std::vector<float> p(model.num_params());
  model.init(p.data(), 3);
  const RandomSample rs(10, 4, 7, 3, 61);
  const SampleView s = rs.view();
  SampleCache<float> c;
  std::vector<int32_t> greedy(rs.N), prev(rs.N, -1), a(rs.N);
  rl::act(model, p.data(), s, c, nullptr, greedy.data());
  for (int k = 0; k < rs.N; ++k)
    if (greedy[k] >= 0) prev[k] = greedy[k];
  const int slot = c.query_slot[0];
  constexpr double kPersist = 0.7;
  constexpr int kDraws = 20000;
  Rng rng(17);
  std::vector<double> logp_av(rs.N);
  int kept = 0;
  double logp_kept = 0.0;
  for (int t = 0; t < kDraws; ++t) {
    rl::act(model, p.data(), s, c, &rng, a.data(), logp_av.data(), prev.data(), kPersist);
    if (a[slot] == prev[slot]) {
      ++kept;
      logp_kept = logp_av[slot];
    }
  }
  // The mixture's probability of the previous action, which the sampler's logp must report too.
  const double expected = std::exp(logp_kept);
  REQUIRE(expected > kPersist);
  // 5 binomial standard errors: a wrong mixture (e.g. persist alone, or pi alone) is far outside.
  const double se = std::sqrt(expected * (1 - expected) / kDraws);
  CHECK(std::fabs(static_cast<double>(kept) / kDraws - expected) < 5 * se);
  // Greedy acting ignores persistence.
  std::vector<int32_t> g2(rs.N);
  rl::act(model, p.data(), s, c, nullptr, g2.data(), nullptr, prev.data(), kPersist);
  CHECK(g2 == greedy);
}
