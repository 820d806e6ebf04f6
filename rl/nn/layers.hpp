// Layers as forward / backward pairs of free functions (llm.c style), templated on the scalar so that
// tests run in double. Backward functions accumulate (+=) into parameter gradients and write (=) the
// input gradient; the forward line being differentiated is quoted above its derivative. Backward
// functions take each weight matrix transposed (Wt = W^T, computed once per parameter update by the
// caller): dx = dy W^T is then a plain product, where a transposed operand would be copied per call.
#pragma once
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "rl/nn/gemm.hpp"
#include "rl/nn/tensor.hpp"

namespace fastsim::nn {

// ---------------------------------------------------------------- linear
// y = x W + b        x: [n, in], W: [in, out], b: [out], y: [n, out]
template <class T>
void linear_forward(Mat<T>& y, const Mat<T>& x, const CMatMap<T>& W, const CRowMap<T>& b) {
  y.resize(x.rows(), W.cols());
  matmul(y, x, Op::N, W, Op::N);
  y.rowwise() += b;
}

// Wt: W^T [out, in].
template <class T>
void linear_backward(Mat<T>* dx, MatMap<T>& dW, RowMap<T>& db, const Mat<T>& dy, const Mat<T>& x, const CMatMap<T>& Wt) {
  // y = x W + b
  matmul(dW, x, Op::T, dy, Op::N, /*accumulate=*/true);
  db += dy.colwise().sum();
  if (dx) {
    dx->resize(dy.rows(), Wt.cols());
    matmul(*dx, dy, Op::N, Wt, Op::N);  // dy W^T
  }
}

// ---------------------------------------------------------------- relu
template <class T>
void relu_forward(Mat<T>& y, const Mat<T>& x) {
  y = x.cwiseMax(T(0));
}

template <class T>
void relu_backward(Mat<T>& dx, const Mat<T>& dy, const Mat<T>& x) {
  // y = max(x, 0)
  dx = (x.array() > T(0)).select(dy, T(0));
}

// ---------------------------------------------------------------- layer norm (over the last axis)
template <class T>
struct LayerNormCache {
  Mat<T> xhat;     // [n, d]
  ColVec<T> rstd;  // [n]
};

constexpr double kLayerNormEps = 1e-5;

// y = (x - mean) / sqrt(var + eps) * g + b    x: [n, d], g, b: [d]
template <class T>
void layernorm_forward(Mat<T>& y, LayerNormCache<T>& c, const Mat<T>& x, const CRowMap<T>& g, const CRowMap<T>& b) {
  const int n = static_cast<int>(x.rows()), d = static_cast<int>(x.cols());
  c.xhat.resize(n, d);
  c.rstd.resize(n);
  for (int i = 0; i < n; ++i) {
    const T mean = x.row(i).mean();
    const T var = (x.row(i).array() - mean).square().mean();
    c.rstd(i) = T(1) / std::sqrt(var + T(kLayerNormEps));
    c.xhat.row(i) = (x.row(i).array() - mean) * c.rstd(i);
  }
  y = (c.xhat.array().rowwise() * g.array()).rowwise() + b.array();
}

template <class T>
void layernorm_backward(Mat<T>& dx, RowMap<T>& dg, RowMap<T>& db, const Mat<T>& dy, const LayerNormCache<T>& c,
                        const CRowMap<T>& g) {
  // y = xhat * g + b
  dg += (dy.array() * c.xhat.array()).colwise().sum().matrix();
  db += dy.colwise().sum();
  // xhat = (x - mean) * rstd  =>  dx = rstd (dxhat - mean(dxhat) - xhat mean(dxhat xhat))
  const Mat<T> dxhat = (dy.array().rowwise() * g.array()).matrix();
  dx.resize(dy.rows(), dy.cols());
  for (int i = 0; i < dy.rows(); ++i) {
    const T m1 = dxhat.row(i).mean();
    const T m2 = (dxhat.row(i).array() * c.xhat.row(i).array()).mean();
    dx.row(i) = c.rstd(i) * (dxhat.row(i).array() - m1 - c.xhat.row(i).array() * m2);
  }
}

// ---------------------------------------------------------------- masked multi-head attention
// out = concat_h softmax(Q_h K_h^T / sqrt(dh) + mask) V_h  Wo + bo,  Q = q Wq + bq, K = kv Wk + bk,
// V = kv Wv + bv.   q: [nq, d], kv: [nk, d], allowed: [nq, nk] (nonzero = may attend).
// Every query must be allowed at least one key (each token sees itself).
template <class T>
struct AttentionParams {
  CMatMap<T> Wq, Wk, Wv, Wo;
  CRowMap<T> bq, bk, bv, bo;
};
template <class T>
struct AttentionGrads {
  MatMap<T> Wq, Wk, Wv, Wo;
  RowMap<T> bq, bk, bv, bo;
};
template <class T>
struct AttentionCache {
  Mat<T> Q, K, V, ctx;    // [nq, d], [nk, d], [nk, d], [nq, d]
  std::vector<Mat<T>> P;  // per head [nq, nk]
};

// The mask of self-attention in which every query may attend every key (no mask is built or read).
struct AllKeys {};

// Row-wise softmax of the scaled scores S, in place, over the allowed keys only: masked entries are
// exactly 0. Whole-matrix array expressions, so that Eigen vectorises the exp (a scalar loop with a
// branch per entry was a third of training time).
template <class T, class Mask>
void masked_softmax_rows(Mat<T>& S, T scale, const Mask& allowed) {
  constexpr bool kAll = std::is_same_v<Mask, AllKeys>;
  if constexpr (kAll) {
    S *= scale;
  } else {
    S = (allowed.array() != typename Mask::Scalar(0)).select(S.array() * scale, -std::numeric_limits<T>::infinity());
  }
  const ColVec<T> mx = S.rowwise().maxCoeff();
  S.array().colwise() -= mx.array();
  S = S.array().exp();  // on a plain matrix: Eigen's packet exp (a broadcast expression fell back to libm)
  // exp(-inf) may come out as a denormal, not 0, from a vectorised exp: masked keys are zeroed.
  if constexpr (!kAll) S = (allowed.array() != typename Mask::Scalar(0)).select(S.array(), T(0));
  const ColVec<T> inv = S.rowwise().sum().cwiseInverse();
  S.array().colwise() *= inv.array();
}

template <class T, class Mask>
void attention_forward(Mat<T>& out, AttentionCache<T>& c, const Mat<T>& q, const Mat<T>& kv, const Mask& allowed,
                       const AttentionParams<T>& p, int heads) {
  const int d = static_cast<int>(q.cols()), dh = d / heads;
  const int nq = static_cast<int>(q.rows());
  const T scale = T(1) / std::sqrt(T(dh));
  linear_forward(c.Q, q, p.Wq, p.bq);
  linear_forward(c.K, kv, p.Wk, p.bk);
  linear_forward(c.V, kv, p.Wv, p.bv);
  c.P.resize(heads);
  c.ctx.resize(nq, d);
  for (int h = 0; h < heads; ++h) {
    Mat<T>& P = c.P[h];
    P.resize(nq, c.K.rows());
    matmul(P, c.Q.middleCols(h * dh, dh), Op::N, c.K.middleCols(h * dh, dh), Op::T);
    masked_softmax_rows(P, scale, allowed);
    matmul(c.ctx.middleCols(h * dh, dh), P, Op::N, c.V.middleCols(h * dh, dh), Op::N);
  }
  linear_forward(out, c.ctx, p.Wo, p.bo);
}

// dq, dkv are written (=). When q and kv are the same tensor the caller adds the two. pt holds the
// weights transposed (its biases are not read).
template <class T>
void attention_backward(Mat<T>& dq, Mat<T>& dkv, AttentionGrads<T>& g, const Mat<T>& dout, const AttentionCache<T>& c,
                        const Mat<T>& q, const Mat<T>& kv, const AttentionParams<T>& pt, int heads) {
  const int d = static_cast<int>(q.cols()), dh = d / heads;
  const T scale = T(1) / std::sqrt(T(dh));
  // out = ctx Wo + bo
  Mat<T> dctx;
  linear_backward(&dctx, g.Wo, g.bo, dout, c.ctx, pt.Wo);
  Mat<T> dQ(c.Q.rows(), d), dK(c.K.rows(), d), dV(c.V.rows(), d);
  for (int h = 0; h < heads; ++h) {
    const Mat<T>& P = c.P[h];
    // ctx_h = P V_h
    Mat<T> dP(P.rows(), P.cols());
    matmul(dP, dctx.middleCols(h * dh, dh), Op::N, c.V.middleCols(h * dh, dh), Op::T);
    matmul(dV.middleCols(h * dh, dh), P, Op::T, dctx.middleCols(h * dh, dh), Op::N);
    // P = softmax(S) row-wise  =>  dS = P (dP - rowsum(dP P)); masked entries have P = 0
    const ColVec<T> rs = (dP.array() * P.array()).rowwise().sum();
    const Mat<T> dS = (P.array() * (dP.array().colwise() - rs.array())).matrix() * scale;
    // S = Q_h K_h^T * scale
    matmul(dQ.middleCols(h * dh, dh), dS, Op::N, c.K.middleCols(h * dh, dh), Op::N);
    matmul(dK.middleCols(h * dh, dh), dS, Op::T, c.Q.middleCols(h * dh, dh), Op::N);
  }
  // Q = q Wq + bq; K = kv Wk + bk; V = kv Wv + bv
  linear_backward(&dq, g.Wq, g.bq, dQ, q, pt.Wq);
  Mat<T> dkv_k, dkv_v;
  linear_backward(&dkv_k, g.Wk, g.bk, dK, kv, pt.Wk);
  linear_backward(&dkv_v, g.Wv, g.bv, dV, kv, pt.Wv);
  dkv = dkv_k + dkv_v;
}

// ---------------------------------------------------------------- feed-forward block
// y = relu(x W1 + b1) W2 + b2
template <class T>
struct FeedForwardCache {
  Mat<T> h, a;  // pre- and post-activation [n, ff]
};

template <class T>
void feedforward_forward(Mat<T>& y, FeedForwardCache<T>& c, const Mat<T>& x, const CMatMap<T>& W1, const CRowMap<T>& b1,
                         const CMatMap<T>& W2, const CRowMap<T>& b2) {
  linear_forward(c.h, x, W1, b1);
  relu_forward(c.a, c.h);
  linear_forward(y, c.a, W2, b2);
}

// W1t, W2t: W1^T, W2^T.
template <class T>
void feedforward_backward(Mat<T>& dx, MatMap<T>& dW1, RowMap<T>& db1, MatMap<T>& dW2, RowMap<T>& db2, const Mat<T>& dy,
                          const FeedForwardCache<T>& c, const Mat<T>& x, const CMatMap<T>& W1t, const CMatMap<T>& W2t) {
  // y = a W2 + b2
  Mat<T> da;
  linear_backward(&da, dW2, db2, dy, c.a, W2t);
  // a = relu(h)
  Mat<T> dh;
  relu_backward(dh, da, c.h);
  // h = x W1 + b1
  linear_backward(&dx, dW1, db1, dh, x, W1t);
}

}  // namespace fastsim::nn
