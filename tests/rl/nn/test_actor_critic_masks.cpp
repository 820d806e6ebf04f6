// The actor-critic beyond its gradients: masking, zero AVs, decentralisation (DVC vs CVC), bit-identical
// updates with 1 and 2 threads, the tokens DVC projects, refused samples.
#include <omp.h>

#include <catch2/catch.hpp>

#include "rl/nn/adam.hpp"
#include "rl/nn/batch_grad.hpp"
#include "rl/nn/ppo_loss.hpp"
#include "tests/rl/nn/nn_test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::nn;
using test::RandomSample;
using test::small;

TEST_CASE("masked actions have probability 0 and are never sampled", "[unit][nn]") {
  ActorCritic<float> model(ModelConfig{});
  std::vector<float> p(model.num_params());
  model.init(p.data(), 1);
  const RandomSample rs(20, 6, 15, 4, 31);
  SampleCache<float> c;
  model.forward(p.data(), rs.view(), c);
  Rng rng(5);
  for (size_t i = 0; i < c.query_slot.size(); ++i) {
    const float* mask = &rs.action_mask[c.query_slot[i] * 6];
    float lp[6];
    masked_log_softmax(lp, c.logits.row(i).data(), mask, 6);
    double total = 0.0;
    for (int a = 0; a < 6; ++a) {
      if (!(mask[a] > 0)) REQUIRE(std::exp(lp[a]) == 0.0f);
      total += std::exp(static_cast<double>(lp[a]));
    }
    CHECK(total == Approx(1.0).margin(1e-5));
    for (int draw = 0; draw < 5000; ++draw) REQUIRE(mask[masked_sample(lp, mask, 6, rng)] > 0);
  }
}

TEST_CASE("log-probability and entropy count activated AVs only, zero AVs are handled", "[unit][nn]") {
  ActorCritic<double> model(small(ActorVariant::DVC));
  std::vector<double> p(model.num_params());
  model.init(p.data(), 2);
  RandomSample rs(10, 4, 7, 3, 41);
  std::vector<int32_t> actions(4, 2);
  for (int k = 0; k < 4; ++k)
    for (int a = 0; a < 6; ++a)
      if (rs.action_mask[k * 6 + a] > 0) actions[k] = a;
  SampleCache<double> c;
  model.forward(p.data(), rs.view(), c);
  double logp3, ent3;
  joint_logp_entropy(c, rs.view(), actions.data(), 6, &logp3, &ent3);
  // Deactivate slot 2: its terms leave the sums, the others are unchanged (DVC).
  double lp_slot2 = 0.0, h_slot2 = 0.0;
  {
    Mat<double> per;
    double l, e;
    joint_logp_entropy(c, rs.view(), actions.data(), 6, &l, &e, &per);
    for (size_t i = 0; i < c.query_slot.size(); ++i)
      if (c.query_slot[i] == 2) {
        lp_slot2 = per(i, actions[2]);
        const float* mask = &rs.action_mask[2 * 6];
        h_slot2 = masked_entropy(per.row(i).data(), mask, 6);
      }
  }
  rs.av_mask[2] = 0.0f;
  model.forward(p.data(), rs.view(), c);
  double logp2, ent2;
  joint_logp_entropy(c, rs.view(), actions.data(), 6, &logp2, &ent2);
  CHECK(logp2 == Approx(logp3 - lp_slot2).margin(1e-12));
  CHECK(ent2 == Approx(ent3 - h_slot2).margin(1e-12));
  // No activated AV at all: empty logits, finite value, zero log-prob and entropy, backward works.
  std::fill(rs.av_mask.begin(), rs.av_mask.end(), 0.0f);
  model.forward(p.data(), rs.view(), c);
  CHECK(c.logits.rows() == 0);
  CHECK(std::isfinite(c.value));
  double l0, e0;
  joint_logp_entropy(c, rs.view(), actions.data(), 6, &l0, &e0);
  CHECK(l0 == 0.0);
  CHECK(e0 == 0.0);
  std::vector<double> g(model.num_params(), 0.0);
  model.backward(p.data(), g.data(), rs.view(), c, Mat<double>(0, 6), 1.0);
  double norm = 0.0;
  for (double x : g) norm += x * x;
  CHECK(norm > 0.0);  // the critic still learns
}

TEST_CASE("DVC: an AV's logits depend only on what it observes, CVC AVs communicate", "[unit][nn]") {
  for (ActorVariant v : {ActorVariant::DVC, ActorVariant::CVC}) {
    ActorCritic<double> model(small(v));
    std::vector<double> p(model.num_params());
    model.init(p.data(), 4);
    RandomSample rs(10, 4, 8, 3, 51);
    // Slot 0 does not see some row r_hidden; slot 1 sees slot 0's vehicle.
    int hidden = -1;
    for (int r = 0; r < rs.C; ++r)
      if (rs.state_mask[r] > 0 && rs.obs_mask[0 * rs.C + r] == 0.0f && r != rs.av_row[0]) hidden = r;
    REQUIRE(hidden >= 0);
    rs.obs_mask[1 * rs.C + rs.av_row[0]] = 1.0f;
    SampleCache<double> c;
    model.forward(p.data(), rs.view(), c);
    const RowVec<double> base = c.logits.row(0);  // slot 0 is query 0
    // (a) Change the features of a vehicle slot 0 does not observe.
    RandomSample changed = rs;
    for (int f = 0; f < 8; ++f) changed.features[hidden * 8 + f] += 0.5f;
    model.forward(p.data(), changed.view(), c);
    const RowVec<double> after_hidden = c.logits.row(0);
    // (b) Another AV (slot 1) stops being a query; its features stay.
    RandomSample fewer = rs;
    fewer.av_mask[1] = 0.0f;
    model.forward(p.data(), fewer.view(), c);
    const RowVec<double> after_fewer = c.logits.row(0);
    if (v == ActorVariant::DVC) {
      CHECK((after_hidden - base).cwiseAbs().maxCoeff() == 0.0);
      CHECK((after_fewer - base).cwiseAbs().maxCoeff() == 0.0);
    } else {
      CHECK((after_hidden - base).cwiseAbs().maxCoeff() > 0.0);  // full observability
      CHECK((after_fewer - base).cwiseAbs().maxCoeff() > 0.0);   // the updated AV tokens are shared
    }
  }
}

TEST_CASE("a batched update is bit-identical with 1 and 2 threads", "[property][nn][determinism]") {
  ActorCritic<float> model(ModelConfig{});
  std::vector<RandomSample> batch;
  for (int b = 0; b < 24; ++b) batch.emplace_back(40, 8, 20 + b % 15, b % 6, 100 + b);
  std::vector<std::vector<int32_t>> actions(batch.size(), std::vector<int32_t>(8, 0));
  for (size_t b = 0; b < batch.size(); ++b)
    for (int k = 0; k < 8; ++k)
      for (int a = 5; a >= 0; --a)
        if (batch[b].action_mask[k * 6 + a] > 0) actions[b][k] = a;  // the first allowed action
  auto update = [&](int threads) {
    omp_set_num_threads(threads);
    std::vector<float> p(model.num_params()), g(model.num_params());
    model.init(p.data(), 9);
    AdamState<float> adam;
    for (int it = 0; it < 2; ++it) {
      batch_gradient<float>(
          model, p.data(), static_cast<int>(batch.size()), [&](int i) { return batch[i].view(); },
          [&](int i, const SampleCache<float>& c, Mat<float>& dl, float& dv) {
            const std::vector<double> old_av(8, -1.0);
            PpoTarget t{actions[i].data(), -1.0, i % 2 ? 1.0 : -1.0, 0.3, old_av.data()};
            return ppo_loss<float>(c, batch[i].view(), t, PpoCoefficients{}, 6, 1.0 / batch.size(),
                                   1.0 / batch.size(), &dl, &dv);
          },
          g.data());
      clip_grad_norm(g.data(), g.size(), 0.5);
      adam_update(p.data(), g.data(), g.size(), adam, AdamConfig{});
    }
    return p;
  };
  const std::vector<float> one = update(1), two = update(2);
  REQUIRE(one.size() == two.size());
  CHECK(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)) == 0);
}

TEST_CASE("DVC projects keys and values only for tokens some activated AV observes; CVC for all", "[unit][nn]") {
  for (ActorVariant v : {ActorVariant::DVC, ActorVariant::CVC}) {
    ActorCritic<double> model(small(v));
    std::vector<double> p(model.num_params());
    model.init(p.data(), 4);
    const RandomSample rs(12, 4, 9, 2, 77);
    SampleCache<double> c;
    model.forward(p.data(), rs.view(), c);
    const int nt = static_cast<int>(c.token_row.size()), nq = static_cast<int>(c.query_slot.size());
    REQUIRE(nq == 2);
    std::vector<int> expected;
    for (int t = 0; t < nt; ++t) {
      bool seen = v == ActorVariant::CVC;
      for (int i = 0; i < nq; ++i) seen = seen || rs.obs_mask[c.query_slot[i] * rs.C + c.token_row[t]] > 0;
      if (seen) expected.push_back(t);
    }
    CHECK(c.key_tok == expected);
    if (v == ActorVariant::DVC) CHECK(static_cast<int>(c.key_tok.size()) < nt);  // the sample hides some
    for (int i = 0; i < nq; ++i) CHECK(c.key_tok[c.query_key[i]] == c.query_tok[i]);
    CHECK(c.actor[0].kv_in.rows() == static_cast<int>(expected.size()));
  }
}

TEST_CASE("a sample whose AV does not see itself or has no allowed action is refused, not NaN", "[unit][nn]") {
  ActorCritic<double> model(small(ActorVariant::DVC));
  std::vector<double> p(model.num_params());
  model.init(p.data(), 4);
  RandomSample blind(10, 4, 7, 2, 9);
  blind.obs_mask[0 * blind.C + blind.av_row[0]] = 0.0f;  // an all-masked attention row for slot 0
  SampleCache<double> c;
  CHECK_THROWS_WITH(model.forward(p.data(), blind.view(), c), Catch::Contains("does not observe itself"));
  RandomSample stuck(10, 4, 7, 2, 9);
  for (int a = 0; a < 6; ++a) stuck.action_mask[1 * 6 + a] = 0.0f;  // an all-masked action row for slot 1
  CHECK_THROWS_WITH(model.forward(p.data(), stuck.view(), c), Catch::Contains("no allowed action"));
}
