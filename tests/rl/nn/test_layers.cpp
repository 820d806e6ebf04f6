// Finite-difference checks (double) of every layer's hand-written backward: inputs and parameters.
#include <catch2/catch.hpp>

#include "rl/nn/layers.hpp"
#include "sim/common/rng.hpp"
#include "tests/rl/nn/nn_test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::nn;
using test::finite_difference;
using test::grad_close;
using test::kFdEps;

namespace {

Mat<double> random_mat(int r, int c, Rng& rng) {
  Mat<double> m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = 2.0 * rng.uniform() - 1.0;
  return m;
}

std::vector<double> random_vec(size_t n, Rng& rng) {
  std::vector<double> v(n);
  for (double& x : v) x = 2.0 * rng.uniform() - 1.0;
  return v;
}

// Checks every entry of `values` (analytic gradients `grads`) against finite differences of loss().
void check_all(std::vector<double*> values, const std::vector<double>& grads, const std::function<double()>& loss) {
  REQUIRE(values.size() == grads.size());
  for (size_t k = 0; k < values.size(); ++k) {
    const double num = finite_difference(loss, *values[k], kFdEps);
    INFO("entry " << k << " analytic " << grads[k] << " numeric " << num);
    REQUIRE(grad_close(grads[k], num));
  }
}

template <class M>
void push(std::vector<double*>& v, std::vector<double>& g, M& m, const M& dm) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    v.push_back(m.data() + i);
    g.push_back(dm.data()[i]);
  }
}

void push(std::vector<double*>& v, std::vector<double>& g, std::vector<double>& m, const std::vector<double>& dm) {
  for (size_t i = 0; i < m.size(); ++i) {
    v.push_back(&m[i]);
    g.push_back(dm[i]);
  }
}

}  // namespace

TEST_CASE("linear backward", "[gradcheck][nn]") {
  Rng rng(1);
  Mat<double> x = random_mat(3, 4, rng), R = random_mat(3, 5, rng);
  std::vector<double> W = random_vec(20, rng), b = random_vec(5, rng), dW(20, 0.0), db(5, 0.0);
  auto loss = [&]() {
    Mat<double> y;
    linear_forward(y, x, CMatMap<double>(W.data(), 4, 5), CRowMap<double>(b.data(), 5));
    return (y.array() * R.array()).sum();
  };
  Mat<double> dx;
  MatMap<double> dWm(dW.data(), 4, 5);
  RowMap<double> dbm(db.data(), 5);
  const Mat<double> Wt = CMatMap<double>(W.data(), 4, 5).transpose();
  linear_backward(&dx, dWm, dbm, R, x, CMatMap<double>(Wt.data(), 5, 4));
  std::vector<double*> v;
  std::vector<double> g;
  push(v, g, x, dx);
  push(v, g, W, dW);
  push(v, g, b, db);
  check_all(v, g, loss);
}

TEST_CASE("layer norm backward", "[gradcheck][nn]") {
  Rng rng(2);
  Mat<double> x = random_mat(3, 6, rng), R = random_mat(3, 6, rng);
  std::vector<double> gain = random_vec(6, rng), bias = random_vec(6, rng), dg(6, 0.0), db(6, 0.0);
  auto loss = [&]() {
    Mat<double> y;
    LayerNormCache<double> c;
    layernorm_forward(y, c, x, CRowMap<double>(gain.data(), 6), CRowMap<double>(bias.data(), 6));
    return (y.array() * R.array()).sum();
  };
  Mat<double> y, dx;
  LayerNormCache<double> c;
  layernorm_forward(y, c, x, CRowMap<double>(gain.data(), 6), CRowMap<double>(bias.data(), 6));
  RowMap<double> dgm(dg.data(), 6), dbm(db.data(), 6);
  layernorm_backward(dx, dgm, dbm, R, c, CRowMap<double>(gain.data(), 6));
  std::vector<double*> v;
  std::vector<double> g;
  push(v, g, x, dx);
  push(v, g, gain, dg);
  push(v, g, bias, db);
  check_all(v, g, loss);
}

TEST_CASE("feed-forward backward", "[gradcheck][nn]") {
  Rng rng(3);
  Mat<double> x = random_mat(3, 4, rng), R = random_mat(3, 4, rng);
  std::vector<double> W1 = random_vec(24, rng), b1 = random_vec(6, rng), W2 = random_vec(24, rng),
                      b2 = random_vec(4, rng);
  std::vector<double> dW1(24, 0.0), db1(6, 0.0), dW2(24, 0.0), db2(4, 0.0);
  auto fwd = [&](Mat<double>& y, FeedForwardCache<double>& c) {
    feedforward_forward(y, c, x, CMatMap<double>(W1.data(), 4, 6), CRowMap<double>(b1.data(), 6),
                        CMatMap<double>(W2.data(), 6, 4), CRowMap<double>(b2.data(), 4));
  };
  auto loss = [&]() {
    Mat<double> y;
    FeedForwardCache<double> c;
    fwd(y, c);
    return (y.array() * R.array()).sum();
  };
  Mat<double> y, dx;
  FeedForwardCache<double> c;
  fwd(y, c);
  MatMap<double> m1(dW1.data(), 4, 6), m2(dW2.data(), 6, 4);
  RowMap<double> v1(db1.data(), 6), v2(db2.data(), 4);
  const Mat<double> W1t = CMatMap<double>(W1.data(), 4, 6).transpose(), W2t = CMatMap<double>(W2.data(), 6, 4).transpose();
  feedforward_backward(dx, m1, v1, m2, v2, R, c, x, CMatMap<double>(W1t.data(), 6, 4), CMatMap<double>(W2t.data(), 4, 6));
  std::vector<double*> v;
  std::vector<double> g;
  push(v, g, x, dx);
  push(v, g, W1, dW1);
  push(v, g, b1, db1);
  push(v, g, W2, dW2);
  push(v, g, b2, db2);
  check_all(v, g, loss);
}

TEST_CASE("masked multi-head attention backward", "[gradcheck][nn]") {
  Rng rng(4);
  const int d = 8, heads = 2, nq = 3, nk = 5;
  Mat<double> q = random_mat(nq, d, rng), kv = random_mat(nk, d, rng), R = random_mat(nq, d, rng);
  Eigen::Matrix<uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> allowed(nq, nk);
  for (int i = 0; i < nq; ++i) {
    for (int j = 0; j < nk; ++j) allowed(i, j) = rng.uniform() < 0.6;
    allowed(i, i) = 1;
  }
  std::vector<std::vector<double>> P(8);
  for (int k = 0; k < 8; ++k) P[k] = random_vec(k < 4 ? d * d : d, rng);
  std::vector<std::vector<double>> dP(8);
  for (int k = 0; k < 8; ++k) dP[k].assign(P[k].size(), 0.0);
  auto params = [&]() {
    return AttentionParams<double>{CMatMap<double>(P[0].data(), d, d), CMatMap<double>(P[1].data(), d, d),
                                   CMatMap<double>(P[2].data(), d, d), CMatMap<double>(P[3].data(), d, d),
                                   CRowMap<double>(P[4].data(), d),    CRowMap<double>(P[5].data(), d),
                                   CRowMap<double>(P[6].data(), d),    CRowMap<double>(P[7].data(), d)};
  };
  auto loss = [&]() {
    Mat<double> out;
    AttentionCache<double> c;
    attention_forward(out, c, q, kv, allowed, params(), heads);
    return (out.array() * R.array()).sum();
  };
  Mat<double> out, dq, dkv;
  AttentionCache<double> c;
  attention_forward(out, c, q, kv, allowed, params(), heads);
  AttentionGrads<double> g{MatMap<double>(dP[0].data(), d, d), MatMap<double>(dP[1].data(), d, d),
                           MatMap<double>(dP[2].data(), d, d), MatMap<double>(dP[3].data(), d, d),
                           RowMap<double>(dP[4].data(), d),    RowMap<double>(dP[5].data(), d),
                           RowMap<double>(dP[6].data(), d),    RowMap<double>(dP[7].data(), d)};
  std::vector<Mat<double>> Wt(4);  // the backward takes the weights transposed
  for (int k = 0; k < 4; ++k) Wt[k] = CMatMap<double>(P[k].data(), d, d).transpose();
  const AttentionParams<double> pt{CMatMap<double>(Wt[0].data(), d, d), CMatMap<double>(Wt[1].data(), d, d),
                                   CMatMap<double>(Wt[2].data(), d, d), CMatMap<double>(Wt[3].data(), d, d),
                                   CRowMap<double>(P[4].data(), d),     CRowMap<double>(P[5].data(), d),
                                   CRowMap<double>(P[6].data(), d),     CRowMap<double>(P[7].data(), d)};
  attention_backward(dq, dkv, g, R, c, q, kv, pt, heads);
  // Masked keys get exactly zero attention weight.
  for (int h = 0; h < heads; ++h)
    for (int i = 0; i < nq; ++i)
      for (int j = 0; j < nk; ++j)
        if (!allowed(i, j)) REQUIRE(c.P[h](i, j) == 0.0);
  std::vector<double*> v;
  std::vector<double> gr;
  push(v, gr, q, dq);
  push(v, gr, kv, dkv);
  for (int k = 0; k < 8; ++k) push(v, gr, P[k], dP[k]);
  check_all(v, gr, loss);
}
