// Forward and hand-written backward of the actor-critic.
#include "rl/nn/actor_critic.hpp"

#include <algorithm>
#include <cmath>

#include "rl/nn/gemm_blocking.hpp"
#include "sim/common/error.hpp"
#include "sim/common/rng.hpp"
#include "sim/common/rng_streams.hpp"

namespace fastsim::nn {
std::string model_config_problem(const ModelConfig& m) {
  // Far above any model this trainer can train in reasonable time, far below sizes that overflow.
  constexpr int kMaxWidth = 4096, kMaxLayers = 64, kMaxIo = 1024;
  auto within = [](int v, int hi) { return v >= 1 && v <= hi; };
  if (!within(m.d, kMaxWidth)) return "--d must be in [1, " + std::to_string(kMaxWidth) + "], got " + std::to_string(m.d);
  if (!within(m.heads, m.d) || m.d % m.heads != 0)
    return "--heads must be a positive divisor of --d (" + std::to_string(m.d) + "), got " + std::to_string(m.heads);
  if (!within(m.ff, 16 * kMaxWidth))
    return "--ff must be in [1, " + std::to_string(16 * kMaxWidth) + "], got " + std::to_string(m.ff);
  if (m.critic_d < 0 || m.critic_d > kMaxWidth)
    return "--critic-d must be in [0, " + std::to_string(kMaxWidth) + "] (0: --d), got " + std::to_string(m.critic_d);
  if (m.critic_heads < 0 || m.critic_heads > m.critic_width())
    return "--critic-heads must be in [0, " + std::to_string(m.critic_width()) + "] (0: --heads), got " +
           std::to_string(m.critic_heads);
  if (m.critic_width() % m.critic_head_count() != 0)
    return "the critic's heads (" + std::to_string(m.critic_head_count()) + ", --critic-heads or --heads) must divide " +
           "--critic-d, got " + std::to_string(m.critic_width());
  if (m.critic_ff < 0 || m.critic_ff > 16 * kMaxWidth)
    return "--critic-ff must be in [0, " + std::to_string(16 * kMaxWidth) + "] (0: --ff), got " +
           std::to_string(m.critic_ff);
  if (!within(m.layers, kMaxLayers))
    return "--layers must be in [1, " + std::to_string(kMaxLayers) + "], got " + std::to_string(m.layers);
  if (!within(m.features, kMaxIo) || !within(m.actions, kMaxIo))
    return "features and actions must be in [1, " + std::to_string(kMaxIo) + "], got " + std::to_string(m.features) +
           " and " + std::to_string(m.actions);
  return "";
}

template <class T>
ActorCritic<T>::ActorCritic(const ModelConfig& cfg) : cfg_(cfg) {
  pin_gemm_blocking();  // the same products, blocked the same way, on every CPU
  if (const std::string problem = model_config_problem(cfg); !problem.empty()) throw InputError("model: " + problem);
  emb1_ = add_linear("embed.fc1", cfg.features, cfg.d);
  emb2_ = add_linear("embed.fc2", cfg.d, cfg.d);
  for (int l = 0; l < cfg.layers; ++l)
    actor_.push_back(add_block("actor.layer" + std::to_string(l), true, cfg.d, cfg.ff));
  actor_final_ = add_layernorm("actor.ln_final", cfg.d);
  head_ = add_linear("actor.head", cfg.d, cfg.actions);
  const int cd = cfg.critic_width();
  if (cfg.critic_projected()) critic_in_ = add_linear("critic.in", cfg.d, cd);
  for (int l = 0; l < cfg.layers; ++l)
    critic_.push_back(add_block("critic.layer" + std::to_string(l), false, cd, cfg.critic_ff_size()));
  critic_final_ = add_layernorm("critic.ln_final", cd);
  value_ = add_linear("critic.value", cd, 1);
}

template <class T>
LinearIdx ActorCritic<T>::add_linear(const std::string& name, int in, int out) {
  LinearIdx l;
  l.in = in;
  l.out = out;
  l.W = layout_.add(name + ".W", in, out);
  l.b = layout_.add(name + ".b", 1, out);
  return l;
}

template <class T>
LayerNormIdx ActorCritic<T>::add_layernorm(const std::string& name, int d) {
  LayerNormIdx n;
  n.d = d;
  n.g = layout_.add(name + ".g", 1, d);
  n.b = layout_.add(name + ".b", 1, d);
  return n;
}

template <class T>
BlockIdx ActorCritic<T>::add_block(const std::string& name, bool cross, int w, int ff) {
  BlockIdx b;
  b.ln_q = add_layernorm(name + ".ln_q", w);
  if (cross) b.ln_kv = add_layernorm(name + ".ln_kv", w);
  b.attn.q = add_linear(name + ".attn.q", w, w);
  b.attn.k = add_linear(name + ".attn.k", w, w);
  b.attn.v = add_linear(name + ".attn.v", w, w);
  b.attn.o = add_linear(name + ".attn.o", w, w);
  b.ln_ff = add_layernorm(name + ".ln_ff", w);
  b.ff1 = add_linear(name + ".ff1", w, ff);
  b.ff2 = add_linear(name + ".ff2", ff, w);
  return b;
}

template <class T>
void ActorCritic<T>::init(T* params, uint64_t seed) const {
  Rng rng(seed, rng_streams::kNetworkInit);
  for (const TensorSpec& t : layout_.tensors()) {
    T* p = params + t.offset;
    const bool is_gain = t.name.size() > 2 && t.name.compare(t.name.size() - 2, 2, ".g") == 0;
    const bool is_bias = t.rows == 1 && !is_gain;
    for (size_t k = 0; k < t.size(); ++k) {
      if (is_gain)
        p[k] = T(1);
      else if (is_bias)
        p[k] = T(0);
      else
        p[k] = static_cast<T>((2.0 * rng.uniform() - 1.0) * std::sqrt(6.0 / (t.rows + t.cols)));
    }
  }
}

template <class T>
Mat<T> ActorCritic<T>::ff_sublayer_forward(const T* p, const BlockIdx& b, BlockCache<T>& bc) const {
  // out = x_mid + FF(LN_ff(x_mid))
  layernorm_forward(bc.ff_norm, bc.ln_ff, bc.x_mid, G(p, b.ln_ff), Bn(p, b.ln_ff));
  feedforward_forward(bc.ff_out, bc.ff, bc.ff_norm, W(p, b.ff1), B(p, b.ff1), W(p, b.ff2), B(p, b.ff2));
  return bc.x_mid + bc.ff_out;
}

template <class T>
Mat<T> ActorCritic<T>::ff_sublayer_backward(const T* p, const T* pt, T* g, const BlockIdx& b, const BlockCache<T>& bc,
                                            const Mat<T>& dout) const {
  // out = x_mid + FF(LN_ff(x_mid))
  Mat<T> dff_norm, dx_mid_ln;
  MatMap<T> dW1 = dW(g, b.ff1), dW2 = dW(g, b.ff2);
  RowMap<T> db1 = dB(g, b.ff1), db2 = dB(g, b.ff2);
  feedforward_backward(dff_norm, dW1, db1, dW2, db2, dout, bc.ff, bc.ff_norm, WT(pt, b.ff1), WT(pt, b.ff2));
  RowMap<T> dgff = dG(g, b.ln_ff), dbff = dBn(g, b.ln_ff);
  layernorm_backward(dx_mid_ln, dgff, dbff, dff_norm, bc.ln_ff, G(p, b.ln_ff));
  return dout + dx_mid_ln;
}

template <class T>
void ActorCritic<T>::forward(const T* p, const SampleView& s, SampleCache<T>& c) const {
  const int d = cfg_.d;
  // Compact the existing vehicles and the activated AVs.
  c.token_row.clear();
  c.query_slot.clear();
  c.query_tok.clear();
  std::vector<int> tok_of_row(s.C, -1);
  for (int r = 0; r < s.C; ++r)
    if (s.state_mask[r] > 0) {
      tok_of_row[r] = static_cast<int>(c.token_row.size());
      c.token_row.push_back(r);
    }
  for (int k = 0; k < s.N; ++k) {
    const int r = s.av_row[k];
    if (s.av_mask[k] > 0 && r >= 0 && r < s.C && tok_of_row[r] >= 0) {
      c.query_slot.push_back(k);
      c.query_tok.push_back(tok_of_row[r]);
    }
  }
  const int nt = static_cast<int>(c.token_row.size()), nq = static_cast<int>(c.query_slot.size());
  c.F.resize(nt, cfg_.features);
  for (int t = 0; t < nt; ++t)
    for (int f = 0; f < cfg_.features; ++f) c.F(t, f) = static_cast<T>(s.features[c.token_row[t] * cfg_.features + f]);
  // Shared embedding: X0 = relu(F W1 + b1) W2 + b2
  linear_forward(c.emb_h, c.F, W(p, emb1_), B(p, emb1_));
  relu_forward(c.emb_a, c.emb_h);
  linear_forward(c.X0, c.emb_a, W(p, emb2_), B(p, emb2_));

  // Actor.
  c.actor.resize(cfg_.layers);
  const bool cvc = cfg_.variant == ActorVariant::CVC;
  auto observes = [&](int i, int t) { return cvc || s.obs_mask[c.query_slot[i] * s.C + c.token_row[t]] > 0; };
  c.key_tok.clear();
  std::vector<int> key_of_tok(nt, -1);
  for (int t = 0; t < nt; ++t) {
    bool seen = false;
    for (int i = 0; i < nq && !seen; ++i) seen = observes(i, t);
    if (seen) {
      key_of_tok[t] = static_cast<int>(c.key_tok.size());
      c.key_tok.push_back(t);
    }
  }
  const int nk = static_cast<int>(c.key_tok.size());
  c.allowed.resize(nq, nk);
  for (int i = 0; i < nq; ++i)
    for (int j = 0; j < nk; ++j) c.allowed(i, j) = observes(i, c.key_tok[j]) ? 1 : 0;
  // Preconditions of the masked softmaxes (an empty row would give NaN): every AV sees itself and has
  // an allowed action; the env guarantees both, a malformed sample is a bug.
  c.query_key.resize(nq);
  for (int i = 0; i < nq; ++i) {
    c.query_key[i] = key_of_tok[c.query_tok[i]];
    if (!observes(i, c.query_tok[i]))
      throw InvariantError("ActorCritic::forward: the AV of slot " + std::to_string(c.query_slot[i]) +
                           " does not observe itself");
    const float* am = s.action_mask + c.query_slot[i] * cfg_.actions;
    if (std::none_of(am, am + cfg_.actions, [](float m) { return m > 0; }))
      throw InvariantError("ActorCritic::forward: the AV of slot " + std::to_string(c.query_slot[i]) +
                           " has no allowed action");
  }
  Mat<T> q(nq, d);
  for (int i = 0; i < nq; ++i) q.row(i) = c.X0.row(c.query_tok[i]);
  for (int l = 0; l < cfg_.layers && nq > 0; ++l) {
    const BlockIdx& b = actor_[l];
    BlockCache<T>& bc = c.actor[l];
    bc.x_in = q;
    layernorm_forward(bc.q_norm, bc.ln_q, bc.x_in, G(p, b.ln_q), Bn(p, b.ln_q));
    bc.kv_in.resize(nk, d);
    for (int j = 0; j < nk; ++j) bc.kv_in.row(j) = c.X0.row(c.key_tok[j]);
    if (cvc)
      for (int i = 0; i < nq; ++i) bc.kv_in.row(c.query_key[i]) = bc.x_in.row(i);
    layernorm_forward(bc.kv_norm, bc.ln_kv, bc.kv_in, G(p, b.ln_kv), Bn(p, b.ln_kv));
    attention_forward(bc.attn_out, bc.attn, bc.q_norm, bc.kv_norm, c.allowed, attn_params(p, b.attn), cfg_.heads);
    bc.x_mid = bc.x_in + bc.attn_out;
    q = ff_sublayer_forward(p, b, bc);
  }
  c.q_out = q;
  c.logits.resize(nq, cfg_.actions);
  if (nq > 0) {
    layernorm_forward(c.q_final, c.ln_actor, c.q_out, G(p, actor_final_), Bn(p, actor_final_));
    linear_forward(c.logits, c.q_final, W(p, head_), B(p, head_));
    for (int i = 0; i < nq; ++i)
      for (int a = 0; a < cfg_.actions; ++a)
        if (!(s.action_mask[c.query_slot[i] * cfg_.actions + a] > 0))
          c.logits(i, a) = -std::numeric_limits<T>::infinity();
  }

  // Critic: self-attention over all existing vehicles.
  c.critic.resize(cfg_.layers);
  Mat<T> x;
  if (cfg_.critic_projected())
    linear_forward(x, c.X0, W(p, critic_in_), B(p, critic_in_));
  else
    x = c.X0;
  for (int l = 0; l < cfg_.layers && nt > 0; ++l) {
    const BlockIdx& b = critic_[l];
    BlockCache<T>& bc = c.critic[l];
    bc.x_in = x;
    layernorm_forward(bc.q_norm, bc.ln_q, bc.x_in, G(p, b.ln_q), Bn(p, b.ln_q));
    attention_forward(bc.attn_out, bc.attn, bc.q_norm, bc.q_norm, AllKeys{}, attn_params(p, b.attn),
                      cfg_.critic_head_count());
    bc.x_mid = bc.x_in + bc.attn_out;
    x = ff_sublayer_forward(p, b, bc);
  }
  c.x_out = x;
  c.pooled = RowVec<T>::Zero(cfg_.critic_width());
  if (nt > 0) {
    layernorm_forward(c.x_final, c.ln_critic, c.x_out, G(p, critic_final_), Bn(p, critic_final_));
    // Sum pooling, divided by the state's capacity C: V still grows with the number of vehicles, but
    // its gradient no longer does (a plain sum over ~100 tokens gave gradient norms of 10^2-10^3).
    c.pooled = c.x_final.colwise().sum() / static_cast<T>(s.C);
  }
  c.value = (c.pooled * W(p, value_))(0, 0) + p[value_.b];
}

template <class T>
void ActorCritic<T>::transpose_weights(const T* p, T* pt) const {
  for (const TensorSpec& t : layout_.tensors()) {
    if (t.rows == 1) {
      std::copy(p + t.offset, p + t.offset + t.size(), pt + t.offset);
      continue;
    }
    MatMap<T>(pt + t.offset, t.cols, t.rows) = CMatMap<T>(p + t.offset, t.rows, t.cols).transpose();
  }
}

template <class T>
void ActorCritic<T>::backward(const T* p, T* g, const SampleView& s, const SampleCache<T>& c, const Mat<T>& dlogits,
                              T dvalue) const {
  ParamVector<T> pt(num_params());
  transpose_weights(p, pt.data());
  backward(p, pt.data(), g, s, c, dlogits, dvalue);
}

template <class T>
void ActorCritic<T>::backward(const T* p, const T* pt, T* g, const SampleView& s, const SampleCache<T>& c,
                              const Mat<T>& dlogits, T dvalue) const {
  const int d = cfg_.d;
  const int nt = static_cast<int>(c.token_row.size()), nq = static_cast<int>(c.query_slot.size());
  Mat<T> dX0 = Mat<T>::Zero(nt, d);

  // ---- actor
  if (nq > 0) {
    // logits = q_final Wh + bh   (masked logits carry no gradient: dlogits is 0 there)
    Mat<T> dq_final;
    MatMap<T> dWh = dW(g, head_);
    RowMap<T> dbh = dB(g, head_);
    linear_backward(&dq_final, dWh, dbh, dlogits, c.q_final, WT(pt, head_));
    // q_final = LN(q_out)
    Mat<T> dq;
    RowMap<T> dgf = dG(g, actor_final_), dbf = dBn(g, actor_final_);
    layernorm_backward(dq, dgf, dbf, dq_final, c.ln_actor, G(p, actor_final_));
    for (int l = cfg_.layers - 1; l >= 0; --l) {
      const BlockIdx& b = actor_[l];
      const BlockCache<T>& bc = c.actor[l];
      const Mat<T> dx_mid = ff_sublayer_backward(p, pt, g, b, bc, dq);
      // x_mid = x_in + Attn(LN_q(x_in), LN_kv(kv_in))
      Mat<T> dq_norm, dkv_norm;
      AttentionGrads<T> ag = attn_grads(g, b.attn);
      attention_backward(dq_norm, dkv_norm, ag, dx_mid, bc.attn, bc.q_norm, bc.kv_norm, attn_params_t(pt, b.attn),
                         cfg_.heads);
      Mat<T> dx_in_ln, dkv_in;
      RowMap<T> dgq = dG(g, b.ln_q), dbq = dBn(g, b.ln_q), dgkv = dG(g, b.ln_kv), dbkv = dBn(g, b.ln_kv);
      layernorm_backward(dx_in_ln, dgq, dbq, dq_norm, bc.ln_q, G(p, b.ln_q));
      layernorm_backward(dkv_in, dgkv, dbkv, dkv_norm, bc.ln_kv, G(p, b.ln_kv));
      dq = dx_mid + dx_in_ln;
      // kv_in = X0[key_tok] (DVC), or with the AV rows replaced by x_in (CVC)
      if (cfg_.variant == ActorVariant::CVC) {
        for (int i = 0; i < nq; ++i) {
          dq.row(i) += dkv_in.row(c.query_key[i]);
          dkv_in.row(c.query_key[i]).setZero();
        }
      }
      for (int j = 0; j < static_cast<int>(c.key_tok.size()); ++j) dX0.row(c.key_tok[j]) += dkv_in.row(j);
    }
    // q_0 = X0[query_tok]
    for (int i = 0; i < nq; ++i) dX0.row(c.query_tok[i]) += dq.row(i);
  }

  // ---- critic
  // value = pooled w + b
  g[value_.b] += dvalue;
  const int cd = cfg_.critic_width();
  MatMap<T>(g + value_.W, cd, 1) += c.pooled.transpose() * dvalue;
  if (nt > 0) {
    // pooled = sum over tokens of x_final / C
    const Mat<T> dx_final = (CMatMap<T>(p + value_.W, 1, cd) * (dvalue / static_cast<T>(s.C))).replicate(nt, 1);
    Mat<T> dx;
    RowMap<T> dgc = dG(g, critic_final_), dbc = dBn(g, critic_final_);
    layernorm_backward(dx, dgc, dbc, dx_final, c.ln_critic, G(p, critic_final_));
    for (int l = cfg_.layers - 1; l >= 0; --l) {
      const BlockIdx& b = critic_[l];
      const BlockCache<T>& bc = c.critic[l];
      const Mat<T> dx_mid = ff_sublayer_backward(p, pt, g, b, bc, dx);
      // x_mid = x_in + Attn(n, n) with n = LN_q(x_in)
      Mat<T> dn_q, dn_kv;
      AttentionGrads<T> ag = attn_grads(g, b.attn);
      attention_backward(dn_q, dn_kv, ag, dx_mid, bc.attn, bc.q_norm, bc.q_norm, attn_params_t(pt, b.attn),
                         cfg_.critic_head_count());
      const Mat<T> dn = dn_q + dn_kv;
      Mat<T> dx_in_ln;
      RowMap<T> dgq = dG(g, b.ln_q), dbq = dBn(g, b.ln_q);
      layernorm_backward(dx_in_ln, dgq, dbq, dn, bc.ln_q, G(p, b.ln_q));
      dx = dx_mid + dx_in_ln;
    }
    if (cfg_.critic_projected()) {
      // x_in = X0 W + b
      Mat<T> dX0_critic;
      MatMap<T> dWi = dW(g, critic_in_);
      RowMap<T> dbi = dB(g, critic_in_);
      linear_backward(&dX0_critic, dWi, dbi, dx, c.X0, WT(pt, critic_in_));
      dX0 += dX0_critic;
    } else {
      dX0 += dx;
    }
  }

  // ---- shared embedding: X0 = relu(F W1 + b1) W2 + b2
  if (nt > 0) {
    Mat<T> da, dh;
    MatMap<T> dW2 = dW(g, emb2_), dW1 = dW(g, emb1_);
    RowMap<T> db2 = dB(g, emb2_), db1 = dB(g, emb1_);
    linear_backward(&da, dW2, db2, dX0, c.emb_a, WT(pt, emb2_));
    relu_backward(dh, da, c.emb_h);
    linear_backward<T>(nullptr, dW1, db1, dh, c.F, WT(pt, emb1_));
  }
}

template <class T>
double ActorCritic<T>::forward_flops(int nt, int nq, int nk) const {
  if (nk < 0) nk = nt;
  // FLOPs = 2 x multiply-adds of every matrix product; softmax and layer norms are not counted.
  const double d = cfg_.d, ff = cfg_.ff, cd = cfg_.critic_width(), cff = cfg_.critic_ff_size();
  const double embed = 2.0 * nt * (cfg_.features * d + d * d);
  const double ffn = 2.0 * (2.0 * d * ff), cffn = 2.0 * (2.0 * cd * cff);  // per token: w -> ff -> w
  double actor = 0.0, critic = cfg_.critic_projected() ? 2.0 * nt * d * cd : 0.0;
  for (int l = 0; l < cfg_.layers; ++l) {
    // projections q (nq), k, v (nk), o (nq); scores and context: 2 * nq * nk * d each
    actor += 2.0 * d * d * (2.0 * nq + 2.0 * nk) + 4.0 * nq * nk * d + nq * ffn;
    critic += 2.0 * cd * cd * (4.0 * nt) + 4.0 * nt * nt * cd + nt * cffn;
  }
  actor += 2.0 * nq * d * cfg_.actions;
  critic += 2.0 * cd;
  return embed + actor + critic;
}

template class ActorCritic<float>;
template class ActorCritic<double>;

}  // namespace fastsim::nn
