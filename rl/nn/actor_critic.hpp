// The asymmetric attention actor-critic of SPEC §6. Every existing vehicle is a token; a shared
// feed-forward embedding maps its 8 features to d. The DVC actor runs masked cross-attention from the
// activated AVs (queries) to the embedded tokens (keys/values, never updated): AVs do not communicate
// and each AV's logits depend only on what it observes. The CVC actor sees everything and updates the
// AV tokens inside the key/value set with the queries every layer. The critic runs self-attention over
// all existing vehicles, sum-pools (divided by C) and maps to V(s). Blocks are pre-LN with residuals.
// Cost follows the real counts: only existing vehicles and activated AVs are computed.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "rl/nn/layers.hpp"
#include "rl/nn/params.hpp"

namespace fastsim::nn {

enum class ActorVariant : uint8_t { DVC = 0, CVC = 1 };

struct ModelConfig {
  int features = 8;
  int actions = 6;
  int d = 64;
  int heads = 4;
  int ff = 128;
  int layers = 2;
  ActorVariant variant = ActorVariant::DVC;
  // The critic's width and feed-forward size (0: the actor's d and ff). A narrower critic reads the
  // shared embedding through a linear projection d -> critic_d.
  int critic_d = 0;
  int critic_ff = 0;
  // The critic's attention heads (0: the actor's). At critic_d 32 the actor's 4 heads are 8 wide, and
  // the critic's n x n attention (about half of the network's time) runs per head on 8-wide products.
  int critic_heads = 0;
  int critic_width() const { return critic_d > 0 ? critic_d : d; }
  int critic_ff_size() const { return critic_ff > 0 ? critic_ff : ff; }
  int critic_head_count() const { return critic_heads > 0 ? critic_heads : heads; }
  bool critic_projected() const { return critic_width() != d; }
};

// Why a model cannot be built from cfg ("" if it can): every size positive and bounded, the heads
// dividing the embedding. Names the options of fastsim-train.
std::string model_config_problem(const ModelConfig& cfg);

// One sample (one environment state) in the env's layout: state_mask [C], features [C x 8],
// av_mask [N], av_row [N], obs_mask [N x C], action_mask [N x 6].
struct SampleView {
  const float* state_mask = nullptr;
  const float* features = nullptr;
  const float* av_mask = nullptr;
  const int32_t* av_row = nullptr;
  const float* obs_mask = nullptr;
  const float* action_mask = nullptr;
  int C = 0, N = 0;
};

struct LinearIdx {
  size_t W = 0, b = 0;
  int in = 0, out = 0;
};
struct LayerNormIdx {
  size_t g = 0, b = 0;
  int d = 0;
};
struct AttentionIdx {
  LinearIdx q, k, v, o;
};
struct BlockIdx {                   // one pre-LN attention block + feed-forward block
  LayerNormIdx ln_q, ln_kv, ln_ff;  // ln_kv unused by the critic (self-attention normalises once)
  AttentionIdx attn;
  LinearIdx ff1, ff2;
};

template <class T>
struct BlockCache {
  Mat<T> x_in, q_norm, kv_in, kv_norm, attn_out, x_mid, ff_norm, ff_out;
  LayerNormCache<T> ln_q, ln_kv, ln_ff;
  AttentionCache<T> attn;
  FeedForwardCache<T> ff;
};

template <class T>
struct SampleCache {
  std::vector<int> token_row;                                                       // compact token -> state row
  std::vector<int> query_slot;                                                      // compact query -> AV slot
  std::vector<int> query_tok;                                                       // compact query -> its token
  // The actor's keys: the tokens some activated AV observes (DVC; the keys and values of the others
  // would never be read), every token (CVC). query_key: the key of each query's own token.
  std::vector<int> key_tok, query_key;
  Eigen::Matrix<uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> allowed;  // [nq, nk] actor mask
  Mat<T> F, emb_h, emb_a, X0;
  std::vector<BlockCache<T>> actor, critic;
  Mat<T> q_out, q_final, logits;  // logits [nq, actions], masked actions = -inf
  LayerNormCache<T> ln_actor, ln_critic;
  Mat<T> x_out, x_final;  // critic (x_in of its first block: X0, or X0 projected to critic_d)
  RowVec<T> pooled;
  T value = 0;
};

template <class T>
class ActorCritic {
 public:
  explicit ActorCritic(const ModelConfig& cfg);  // throws InputError if model_config_problem(cfg) says why
  const ModelConfig& config() const { return cfg_; }
  const ParamLayout& layout() const { return layout_; }
  size_t num_params() const { return layout_.total(); }

  // Deterministic initialisation: Xavier-uniform weights, zero biases, unit layer-norm gains.
  void init(T* params, uint64_t seed) const;

  void forward(const T* params, const SampleView& s, SampleCache<T>& c) const;
  // Gradients of (sum over queries of dlogits . logits + dvalue * V) accumulated into grads.
  // dlogits [nq, actions] must be 0 at masked actions. transposed: transpose_weights(params), computed
  // once per parameter update and shared by every sample's backward (the form without it computes it).
  void backward(const T* params, const T* transposed, T* grads, const SampleView& s, const SampleCache<T>& c,
                const Mat<T>& dlogits, T dvalue) const;
  void backward(const T* params, T* grads, const SampleView& s, const SampleCache<T>& c, const Mat<T>& dlogits,
                T dvalue) const;
  // transposed (num_params) = params with every weight matrix [in, out] stored as its transpose
  // [out, in] at the same offset (biases and gains copied).
  void transpose_weights(const T* params, T* transposed) const;

  // FLOPs (2 x multiply-adds) of one forward pass for nt tokens, nq queries and nk actor keys (-1: every
  // token), for GFLOP/s figures; of the pass that filled c.
  double forward_flops(int nt, int nq, int nk = -1) const;
  double forward_flops(const SampleCache<T>& c) const {
    return forward_flops(static_cast<int>(c.token_row.size()), static_cast<int>(c.query_slot.size()),
                         static_cast<int>(c.key_tok.size()));
  }

 private:
  LinearIdx add_linear(const std::string& name, int in, int out);
  LayerNormIdx add_layernorm(const std::string& name, int d);
  BlockIdx add_block(const std::string& name, bool cross, int width, int ff);
  // The feed-forward half of a block, shared by actor and critic: x_mid -> x_mid + FF(LN_ff(x_mid)).
  Mat<T> ff_sublayer_forward(const T* p, const BlockIdx& b, BlockCache<T>& bc) const;
  Mat<T> ff_sublayer_backward(const T* p, const T* pt, T* g, const BlockIdx& b, const BlockCache<T>& bc,
                              const Mat<T>& dout) const;

  CMatMap<T> W(const T* p, const LinearIdx& l) const { return CMatMap<T>(p + l.W, l.in, l.out); }
  // W^T in transpose_weights' buffer pt.
  CMatMap<T> WT(const T* pt, const LinearIdx& l) const { return CMatMap<T>(pt + l.W, l.out, l.in); }
  CRowMap<T> B(const T* p, const LinearIdx& l) const { return CRowMap<T>(p + l.b, l.out); }
  MatMap<T> dW(T* g, const LinearIdx& l) const { return MatMap<T>(g + l.W, l.in, l.out); }
  RowMap<T> dB(T* g, const LinearIdx& l) const { return RowMap<T>(g + l.b, l.out); }
  CRowMap<T> G(const T* p, const LayerNormIdx& n) const { return CRowMap<T>(p + n.g, n.d); }
  CRowMap<T> Bn(const T* p, const LayerNormIdx& n) const { return CRowMap<T>(p + n.b, n.d); }
  RowMap<T> dG(T* g, const LayerNormIdx& n) const { return RowMap<T>(g + n.g, n.d); }
  RowMap<T> dBn(T* g, const LayerNormIdx& n) const { return RowMap<T>(g + n.b, n.d); }
  AttentionParams<T> attn_params(const T* p, const AttentionIdx& a) const {
    return {W(p, a.q), W(p, a.k), W(p, a.v), W(p, a.o), B(p, a.q), B(p, a.k), B(p, a.v), B(p, a.o)};
  }
  AttentionParams<T> attn_params_t(const T* pt, const AttentionIdx& a) const {
    return {WT(pt, a.q), WT(pt, a.k), WT(pt, a.v), WT(pt, a.o), B(pt, a.q), B(pt, a.k), B(pt, a.v), B(pt, a.o)};
  }
  AttentionGrads<T> attn_grads(T* g, const AttentionIdx& a) const {
    return {dW(g, a.q), dW(g, a.k), dW(g, a.v), dW(g, a.o), dB(g, a.q), dB(g, a.k), dB(g, a.v), dB(g, a.o)};
  }

  ModelConfig cfg_;
  ParamLayout layout_;
  LinearIdx emb1_, emb2_, head_, value_, critic_in_;  // critic_in_: only when the critic is narrower
  std::vector<BlockIdx> actor_, critic_;
  LayerNormIdx actor_final_, critic_final_;
};

}  // namespace fastsim::nn
