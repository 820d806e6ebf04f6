// The actor-critic: whole-model and PPO-loss gradient checks (double), masking, zero AVs,
// decentralisation (DVC vs CVC), bit-identical updates with 1 and 2 threads.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cstring>

#include "rl/nn/adam.hpp"
#include "rl/nn/batch_grad.hpp"
#include "rl/nn/ppo_loss.hpp"
#include "tests/rl/nn/nn_test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::nn;
using test::finite_difference;
using test::grad_close;
using test::kFdEps;
using test::RandomSample;

namespace {

ModelConfig small(ActorVariant v) {
  ModelConfig m;
  m.d = 8;
  m.heads = 2;
  m.ff = 12;
  m.layers = 2;
  m.variant = v;
  return m;
}

// A linear functional of the outputs: sum over allowed logits of R * logit + w * V.
double probe_loss(const ActorCritic<double>& model, const std::vector<double>& p, const SampleView& s,
                  const Mat<double>& R, double w) {
  SampleCache<double> c;
  model.forward(p.data(), s, c);
  double loss = w * c.value;
  for (int i = 0; i < c.logits.rows(); ++i)
    for (int a = 0; a < c.logits.cols(); ++a)
      if (std::isfinite(c.logits(i, a))) loss += R(i, a) * c.logits(i, a);
  return loss;
}

// Every parameter's gradient of probe_loss against central finite differences, for one model and one
// random sample with 3 activated AVs (parameters perturbed so that none sits at a special value).
void check_whole_model_gradients(const ModelConfig& m, uint64_t init_seed, uint64_t rng_seed, uint64_t sample_seed,
                                 double w, const char* label) {
  ActorCritic<double> model(m);
  std::vector<double> p(model.num_params());
  model.init(p.data(), init_seed);
  Rng rng(rng_seed);
  for (double& x : p) x += 0.1 * (2.0 * rng.uniform() - 1.0);
  const RandomSample rs(10, 4, 7, 3, sample_seed);
  const SampleView s = rs.view();
  SampleCache<double> c;
  model.forward(p.data(), s, c);
  REQUIRE(c.query_slot.size() == 3);
  REQUIRE(c.pooled.size() == m.critic_width());
  Mat<double> R(c.logits.rows(), c.logits.cols());
  for (int i = 0; i < R.rows(); ++i)
    for (int a = 0; a < R.cols(); ++a) R(i, a) = std::isfinite(c.logits(i, a)) ? 2.0 * rng.uniform() - 1.0 : 0.0;
  std::vector<double> g(model.num_params(), 0.0);
  model.backward(p.data(), g.data(), s, c, R, w);
  int checked = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const double num = finite_difference([&]() { return probe_loss(model, p, s, R, w); }, p[k], kFdEps);
    INFO(label << " parameter " << k << " analytic " << g[k] << " numeric " << num);
    REQUIRE(grad_close(g[k], num));
    ++checked;
  }
  CHECK(checked == static_cast<int>(model.num_params()));
}

}  // namespace

TEST_CASE("whole actor-critic backward matches finite differences (DVC and CVC)", "[gradcheck][nn]") {
  check_whole_model_gradients(small(ActorVariant::DVC), 7, 11, 5, 0.7, "DVC");
  check_whole_model_gradients(small(ActorVariant::CVC), 7, 11, 5, 0.7, "CVC");
}

TEST_CASE("a critic narrower than the actor: projection and blocks match finite differences", "[gradcheck][nn]") {
  ModelConfig m = small(ActorVariant::DVC);
  m.critic_d = 4;
  m.critic_ff = 6;
  // The critic's blocks shrank and a projection was added.
  REQUIRE(ActorCritic<double>(m).num_params() < ActorCritic<double>(small(ActorVariant::DVC)).num_params());
  check_whole_model_gradients(m, 5, 13, 9, 0.9, "narrow critic");
  ModelConfig bad = small(ActorVariant::DVC);
  bad.critic_d = 5;  // 2 heads do not divide 5
  CHECK(model_config_problem(bad).find("--critic-d") != std::string::npos);
}

TEST_CASE("a critic with its own number of heads matches finite differences", "[gradcheck][nn]") {
  // The actor keeps 2 heads; the critic attends with 1 (width 8) and with 4 (width 2 each).
  for (int heads : {1, 4}) {
    ModelConfig m = small(ActorVariant::DVC);
    m.critic_heads = heads;
    // Same parameters as the actor-headed critic: heads split the projections, they add none.
    REQUIRE(ActorCritic<double>(m).num_params() == ActorCritic<double>(small(ActorVariant::DVC)).num_params());
    check_whole_model_gradients(m, 6, 12, 4, 0.8, heads == 1 ? "one-headed critic" : "four-headed critic");
  }
  ModelConfig narrow = small(ActorVariant::DVC);
  narrow.critic_d = 4;
  narrow.critic_heads = 1;
  check_whole_model_gradients(narrow, 5, 13, 9, 0.9, "narrow one-headed critic");
  ModelConfig bad = small(ActorVariant::DVC);
  bad.critic_heads = 3;  // does not divide the critic's width 8
  CHECK(model_config_problem(bad).find("--critic-heads") != std::string::npos);
  bad.critic_heads = -1;
  CHECK(model_config_problem(bad).find("--critic-heads") != std::string::npos);
  bad.critic_heads = 16;  // more heads than the critic is wide
  CHECK(model_config_problem(bad).find("--critic-heads") != std::string::npos);
}

TEST_CASE("PPO loss gradient end to end", "[gradcheck][nn][ppo]") {
  ActorCritic<double> model(small(ActorVariant::DVC));
  std::vector<double> p(model.num_params());
  model.init(p.data(), 3);
  std::vector<RandomSample> batch = {RandomSample(10, 4, 7, 3, 21), RandomSample(10, 4, 5, 2, 22),
                                     RandomSample(10, 4, 6, 0, 23)};
  std::vector<std::vector<int32_t>> actions;
  for (const RandomSample& rs : batch) {
    std::vector<int32_t> a(rs.N, 0);
    for (int k = 0; k < rs.N; ++k)
      for (int x = 0; x < 6; ++x)
        if (rs.action_mask[k * 6 + x] > 0) a[k] = x;  // the last allowed action
    actions.push_back(a);
  }
  // Old log-probs near the current ones (ratio inside the clip range) for two samples, far for one;
  // per AV, the offsets alternate inside and outside the clip range (both branches of the min).
  const double offsets[3] = {0.05, -0.1, 1.0};
  const double av_offsets[4] = {0.05, -0.5, -0.1, 0.6};
  std::vector<std::vector<double>> old_av(batch.size());
  std::vector<PpoTarget> targets;
  int outside_clip = 0;
  for (size_t b = 0; b < batch.size(); ++b) {
    SampleCache<double> c;
    model.forward(p.data(), batch[b].view(), c);
    double logp, ent;
    Mat<double> lp;
    joint_logp_entropy(c, batch[b].view(), actions[b].data(), 6, &logp, &ent, &lp);
    old_av[b].assign(batch[b].N, 0.0);
    for (size_t i = 0; i < c.query_slot.size(); ++i) {
      const int slot = c.query_slot[i];
      old_av[b][slot] = lp(i, actions[b][slot]) + av_offsets[slot % 4];
      outside_clip += std::fabs(av_offsets[slot % 4]) > 0.2;
    }
    targets.push_back({actions[b].data(), logp + offsets[b], b == 1 ? -0.8 : 1.3, 0.5 * (b + 1), old_av[b].data()});
  }
  REQUIRE(outside_clip > 0);
  for (RatioForm form : {RatioForm::PerAv, RatioForm::Joint}) {
    PpoCoefficients k;
    k.ratio = form;
    auto total_loss = [&]() {
      double l = 0.0;
      for (size_t b = 0; b < batch.size(); ++b) {
        SampleCache<double> c;
        model.forward(p.data(), batch[b].view(), c);
        l += ppo_loss<double>(c, batch[b].view(), targets[b], k, 6, 0.3, 1.0 / batch.size(), nullptr, nullptr);
      }
      return l;
    };
    std::vector<double> g(model.num_params(), 0.0);
    for (size_t b = 0; b < batch.size(); ++b) {
      SampleCache<double> c;
      model.forward(p.data(), batch[b].view(), c);
      Mat<double> dlogits;
      double dv = 0.0;
      ppo_loss<double>(c, batch[b].view(), targets[b], k, 6, 0.3, 1.0 / batch.size(), &dlogits, &dv);
      model.backward(p.data(), g.data(), batch[b].view(), c, dlogits, dv);
    }
    for (size_t i = 0; i < p.size(); ++i) {
      const double num = finite_difference(total_loss, p[i], kFdEps);
      INFO((form == RatioForm::PerAv ? "per-AV" : "joint") << " ratio, parameter " << i << " analytic " << g[i]
                                                              << " numeric " << num);
      REQUIRE(grad_close(g[i], num));
    }
  }
}

TEST_CASE("imitation loss: gradient matches finite differences, and descent makes the teacher's actions likely",
          "[gradcheck][nn][ppo]") {
  ActorCritic<double> model(small(ActorVariant::DVC));
  std::vector<double> p(model.num_params());
  model.init(p.data(), 5);
  std::vector<RandomSample> batch = {RandomSample(10, 4, 7, 3, 31), RandomSample(10, 4, 6, 2, 32)};
  std::vector<std::vector<int32_t>> actions;
  for (const RandomSample& rs : batch) {
    std::vector<int32_t> a(rs.N, 0);
    for (int k = 0; k < rs.N; ++k)
      for (int x = 0; x < 6; ++x)
        if (rs.action_mask[k * 6 + x] > 0 && (a[k] == 0 || x % 2 == k % 2)) a[k] = x;  // differs per slot
    actions.push_back(a);
  }
  std::vector<PpoTarget> targets;
  for (size_t b = 0; b < batch.size(); ++b) targets.push_back({actions[b].data(), 0.0, 0.0, 0.7 * (b + 1), nullptr});
  PpoCoefficients k;
  k.entropy_coef = 0.05;  // large enough that a wrong entropy gradient would show
  auto total = [&](std::vector<double>* g, double* cross_entropy) {
    double l = 0.0;
    for (size_t b = 0; b < batch.size(); ++b) {
      SampleCache<double> c;
      model.forward(p.data(), batch[b].view(), c);
      Mat<double> dlogits;
      double dv = 0.0;
      PpoTerms t;
      l += imitation_loss<double>(c, batch[b].view(), targets[b], k, 6, 0.4, 0.5, g ? &dlogits : nullptr,
                                  g ? &dv : nullptr, &t);
      if (cross_entropy) *cross_entropy += t.policy;
      if (g) model.backward(p.data(), g->data(), batch[b].view(), c, dlogits, dv);
    }
    return l;
  };
  std::vector<double> g(model.num_params(), 0.0);
  total(&g, nullptr);
  for (size_t i = 0; i < p.size(); ++i) {
    const double num = finite_difference([&] { return total(nullptr, nullptr); }, p[i], kFdEps);
    INFO("parameter " << i << " analytic " << g[i] << " numeric " << num);
    REQUIRE(grad_close(g[i], num));
  }
  // Plain gradient descent on the loss: the cross-entropy of the teacher's actions falls well below
  // its start (the student learns them).
  double ce0 = 0.0, ce = 0.0;
  total(nullptr, &ce0);
  constexpr double kStep = 0.1;
  for (int it = 0; it < 200; ++it) {
    std::fill(g.begin(), g.end(), 0.0);
    total(&g, nullptr);
    for (size_t i = 0; i < p.size(); ++i) p[i] -= kStep * g[i];
  }
  total(nullptr, &ce);
  CHECK(ce < 0.25 * ce0);
}

TEST_CASE("the per-AV surrogate clips each AV, the joint one the product of all", "[unit][nn][ppo]") {
  // 20 activated AVs whose policies each moved by a log-ratio of 0.05 (inside the clip range of 0.2):
  // the joint ratio is e^1 = 2.7, far outside it.
  ActorCritic<double> model(small(ActorVariant::DVC));
  std::vector<double> p(model.num_params());
  model.init(p.data(), 4);
  const RandomSample rs(30, 20, 30, 20, 41);
  SampleCache<double> c;
  model.forward(p.data(), rs.view(), c);
  const int nq = static_cast<int>(c.query_slot.size());
  REQUIRE(nq >= 15);
  std::vector<int32_t> actions(rs.N, 0);
  for (int k = 0; k < rs.N; ++k)
    for (int x = 0; x < 6; ++x)
      if (rs.action_mask[k * 6 + x] > 0) actions[k] = x;
  double logp, ent;
  Mat<double> lp;
  joint_logp_entropy(c, rs.view(), actions.data(), 6, &logp, &ent, &lp);
  constexpr double kMoved = 0.05;
  std::vector<double> old_av(rs.N, 0.0);
  for (int i = 0; i < nq; ++i) old_av[c.query_slot[i]] = lp(i, actions[c.query_slot[i]]) - kMoved;
  const PpoTarget tgt{actions.data(), logp - kMoved * nq, 1.0, 0.0, old_av.data()};
  PpoCoefficients per_av, joint;
  joint.ratio = RatioForm::Joint;
  PpoTerms tp, tj;
  Mat<double> dp, dj;
  double dv;
  ppo_loss<double>(c, rs.view(), tgt, per_av, 6, 1.0, 1.0, &dp, &dv, &tp);
  ppo_loss<double>(c, rs.view(), tgt, joint, 6, 1.0, 1.0, &dj, &dv, &tj);
  constexpr double kSumTol = 1e-9;  // sums of nq exact terms
  CHECK(tp.clipped_avs == 0);
  CHECK(tj.clipped);  // positive advantage, ratio 2.7 > 1.2: the joint surrogate gives no gradient
  CHECK(tp.policy == Approx(-nq * std::exp(kMoved)).epsilon(kSumTol));
  CHECK(tj.policy == Approx(-1.2).epsilon(kSumTol));
  // per-AV approx. KL: sum of (r - 1) - log r at r = e^0.05
  CHECK(tp.kl_av == Approx(nq * (std::expm1(kMoved) - kMoved)).epsilon(kSumTol));
  // The joint gradient is the entropy bonus's only; the per-AV one pushes every taken action up
  // (where the AV has a choice: with one allowed action both are 0).
  int pushed = 0;
  for (int i = 0; i < nq; ++i) {
    const int a = actions[c.query_slot[i]];
    if (!(lp(i, a) < 0)) continue;
    CHECK(dp(i, a) < dj(i, a));
    ++pushed;
  }
  CHECK(pushed > nq / 2);
}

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
