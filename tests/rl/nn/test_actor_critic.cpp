// The actor-critic's gradients: the whole model and the PPO and imitation losses against finite
// differences (double), and the per-AV and joint clipping (test_actor_critic_masks.cpp: the rest).
#include <catch2/catch.hpp>
#include <cstring>

#include "rl/nn/batch_grad.hpp"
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
