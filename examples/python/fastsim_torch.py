"""The actor-critic of SPEC 6 in PyTorch, with the C++ network's parameter layout (rl/nn/actor_critic.cpp):
one flat parameter vector whose named slices are the tensors in the C++ order, so a fastsim checkpoint
loads as it is and gradients compare entry by entry with the C++ backward.

Batched: a batch of observations (the env's dict, [S, ...]) is compacted to the existing vehicles
(tokens, padded to the batch's largest count) and the activated AVs (queries), as the C++ code does per
sample; padding is masked out everywhere, so the result equals the per-sample computation.

    model = ActorCritic(config)                  # config: dict of the C++ ModelConfig fields
    model = ActorCritic.from_checkpoint(path)    # a policy.bin / checkpoint.bin of fastsim-train
    logits, value, active = model(obs)           # logits [S, N, 6] (-inf masked), value [S], active [S, N]
"""

import math
import struct

import torch
import torch.nn.functional as Fn

LN_EPS = 1e-5  # rl/nn/layers.hpp kLayerNormEps

TRAINER_DEFAULTS = dict(features=8, actions=6, d=64, heads=4, ff=128, layers=2, variant="dvc", critic_d=32,
                        critic_ff=64, critic_heads=1)


def _full_config(cfg):
    c = dict(TRAINER_DEFAULTS)
    c.update(cfg)
    # 0 means "the actor's" as in ModelConfig.
    c["critic_d"] = c["critic_d"] or c["d"]
    c["critic_ff"] = c["critic_ff"] or c["ff"]
    c["critic_heads"] = c["critic_heads"] or c["heads"]
    return c


def param_layout(cfg):
    """[(name, rows, cols)] in the C++ order (ActorCritic's constructor)."""
    c = _full_config(cfg)
    out = []

    def linear(name, i, o):
        out.extend([(name + ".W", i, o), (name + ".b", 1, o)])

    def norm(name, d):
        out.extend([(name + ".g", 1, d), (name + ".b", 1, d)])

    def block(name, cross, w, ff):
        norm(name + ".ln_q", w)
        if cross:
            norm(name + ".ln_kv", w)
        for p in "qkvo":
            linear(f"{name}.attn.{p}", w, w)
        norm(name + ".ln_ff", w)
        linear(name + ".ff1", w, ff)
        linear(name + ".ff2", ff, w)

    d, cd = c["d"], c["critic_d"]
    linear("embed.fc1", c["features"], d)
    linear("embed.fc2", d, d)
    for layer in range(c["layers"]):
        block(f"actor.layer{layer}", True, d, c["ff"])
    norm("actor.ln_final", d)
    linear("actor.head", d, c["actions"])
    if cd != d:
        linear("critic.in", d, cd)
    for layer in range(c["layers"]):
        block(f"critic.layer{layer}", False, cd, c["critic_ff"])
    norm("critic.ln_final", cd)
    linear("critic.value", cd, 1)
    return out


def read_checkpoint(path):
    """A fastsim checkpoint (rl/nn/checkpoint.cpp): (model config, [(name, rows, cols)], params float32
    tensor, extra bytes). The checksum and the shapes are checked."""
    data = open(path, "rb").read()
    if len(data) < 16 or data[:8] != b"FSIMCKPT":
        raise ValueError(f"{path}: not a fastsim checkpoint (bad magic)")
    h = 1469598103934665603
    for byte in data[:-8]:  # FNV-1a, as checkpoint_checksum
        h = ((h ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    if h != struct.unpack_from("<Q", data, len(data) - 8)[0]:
        raise ValueError(f"{path}: checkpoint checksum mismatch (truncated or corrupted file)")
    pos = 8

    def take(fmt):
        nonlocal pos
        v = struct.unpack_from("<" + fmt, data, pos)
        pos += struct.calcsize("<" + fmt)
        return v if len(v) > 1 else v[0]

    version = take("I")
    if not 1 <= version <= 3:
        raise ValueError(f"{path}: checkpoint format version {version}, expected 1 to 3")
    features, actions, d, heads, ff, layers, variant = take("7I")
    critic_d, critic_ff = take("2I") if version >= 2 else (0, 0)
    critic_heads = take("I") if version >= 3 else 0
    cfg = dict(features=features, actions=actions, d=d, heads=heads, ff=ff, layers=layers,
               variant="cvc" if variant == 1 else "dvc", critic_d=critic_d, critic_ff=critic_ff,
               critic_heads=critic_heads)
    tensors = []
    for _ in range(take("I")):
        n = take("I")
        name = data[pos:pos + n].decode()
        pos += n
        rows, cols = take("2I")
        tensors.append((name, rows, cols))
    n = take("Q")
    params = torch.frombuffer(bytearray(data[pos:pos + 4 * n]), dtype=torch.float32)
    pos += 4 * n
    if take("I") == 1:
        pos += 8 + 8 * n  # Adam's step and moments: not needed to act or to check gradients
    extra = data[pos + 8:pos + 8 + take("Q")]
    return cfg, tensors, params, extra


class ActorCritic(torch.nn.Module):
    def __init__(self, config, dtype=torch.float32):
        super().__init__()
        self.cfg = _full_config(config)
        self.layout = param_layout(self.cfg)
        self.offsets = {}
        off = 0
        for name, rows, cols in self.layout:
            self.offsets[name] = (off, rows, cols)
            off += rows * cols
        self.flat = torch.nn.Parameter(torch.zeros(off, dtype=dtype))
        self.init_xavier()

    @classmethod
    def from_checkpoint(cls, path, dtype=torch.float32):
        cfg, tensors, params, _ = read_checkpoint(path)
        model = cls(cfg, dtype)
        if tensors != model.layout:
            raise ValueError(f"{path}: tensors do not match the model's layout")
        with torch.no_grad():
            model.flat.copy_(params.to(dtype))
        return model

    def init_xavier(self, generator=None):
        """Xavier-uniform weights, zero biases, unit gains (as ActorCritic::init, another RNG)."""
        with torch.no_grad():
            for name, rows, cols in self.layout:
                t = self.p(name)
                if name.endswith(".g"):
                    t.fill_(1.0)
                elif rows == 1:
                    t.zero_()
                else:
                    a = math.sqrt(6.0 / (rows + cols))
                    t.uniform_(-a, a, generator=generator)

    def p(self, name):
        off, rows, cols = self.offsets[name]
        t = self.flat[off:off + rows * cols]
        return t.view(cols) if rows == 1 else t.view(rows, cols)

    # ------------------------------------------------------------------ layers
    def _linear(self, name, x):
        return x @ self.p(name + ".W") + self.p(name + ".b")

    def _norm(self, name, x):
        return Fn.layer_norm(x, (x.shape[-1],), self.p(name + ".g"), self.p(name + ".b"), LN_EPS)

    def _attention(self, name, q, kv, allowed, heads):
        # q [S, Q, w], kv [S, K, w], allowed [S, Q, K] (every row allows at least one key)
        S, Q, w = q.shape
        K, dh = kv.shape[1], w // heads
        Qh = self._linear(name + ".q", q).view(S, Q, heads, dh).transpose(1, 2)
        Kh = self._linear(name + ".k", kv).view(S, K, heads, dh).transpose(1, 2)
        Vh = self._linear(name + ".v", kv).view(S, K, heads, dh).transpose(1, 2)
        scores = (Qh @ Kh.transpose(-1, -2)) / math.sqrt(dh)
        scores = scores.masked_fill(~allowed[:, None], float("-inf"))
        ctx = torch.softmax(scores, dim=-1) @ Vh
        return self._linear(name + ".o", ctx.transpose(1, 2).reshape(S, Q, w))

    def _ff(self, name, x):
        return self._linear(name + ".ff2", torch.relu(self._linear(name + ".ff1", self._norm(name + ".ln_ff", x))))

    # ------------------------------------------------------------------ forward
    def forward(self, obs):
        """obs: dict of tensors or arrays [S, ...] (the VecEnv's). Returns logits [S, N, actions] (masked
        actions -inf; rows of slots without an activated AV 0), V [S] and the activated slots [S, N]."""
        dt = self.flat.dtype
        o = {k: torch.as_tensor(v) for k, v in obs.items()}
        sm, feats, am, row = o["state_mask"] > 0, o["features"].to(dt), o["av_mask"] > 0, o["av_row"].long()
        S, C = sm.shape
        N = am.shape[1]
        ar_c = torch.arange(C)
        # Tokens: the existing vehicles in row order, padded to the batch's largest count T.
        counts = sm.sum(1)
        T = max(int(counts.max()), 1)
        tok_rows = torch.argsort(torch.where(sm, ar_c, ar_c + C), dim=1)[:, :T]
        tok_valid = torch.arange(T)[None, :] < counts[:, None]
        tok_of_row = torch.full((S, C), -1, dtype=torch.long)
        tok_of_row.scatter_(1, tok_rows, torch.where(tok_valid, torch.arange(T)[None, :], -1))
        x = feats.gather(1, tok_rows[..., None].expand(S, T, feats.shape[2]))
        # Queries: the activated AVs whose row holds an existing vehicle, in slot order.
        row_c = row.clamp(0, C - 1)
        active = am & (row >= 0) & (row < C) & (tok_of_row.gather(1, row_c) >= 0)
        nq = active.sum(1)
        Q = max(int(nq.max()), 1)
        ar_n = torch.arange(N)
        q_slot = torch.argsort(torch.where(active, ar_n, ar_n + N), dim=1)[:, :Q]
        q_valid = torch.arange(Q)[None, :] < nq[:, None]
        q_tok = tok_of_row.gather(1, row_c.gather(1, q_slot)).clamp(min=0)
        first_key = (torch.arange(T) == 0)[None, None, :]  # what padded query rows attend (no NaN)

        # Shared embedding: X0 = relu(F W1 + b1) W2 + b2
        X0 = self._linear("embed.fc2", torch.relu(self._linear("embed.fc1", x)))
        d = self.cfg["d"]
        cvc = self.cfg["variant"] == "cvc"
        if cvc:
            allowed = tok_valid[:, None, :].expand(S, Q, T)
        else:
            om_q = o["obs_mask"].gather(1, q_slot[..., None].expand(S, Q, C)) > 0
            allowed = om_q.gather(2, tok_rows[:, None, :].expand(S, Q, T)) & tok_valid[:, None, :]
        allowed = allowed | (~q_valid[..., None] & first_key)
        # one_hot[s, i, t]: query i is token t (valid queries only): the CVC actor's update of the AV rows.
        one_hot = ((q_tok[..., None] == torch.arange(T)) & q_valid[..., None]).to(dt)
        is_query_tok = one_hot.sum(1) > 0
        q = X0.gather(1, q_tok[..., None].expand(S, Q, d))
        for layer in range(self.cfg["layers"]):
            name = f"actor.layer{layer}"
            kv = torch.where(is_query_tok[..., None], torch.einsum("sqt,sqd->std", one_hot, q), X0) if cvc else X0
            q_mid = q + self._attention(name + ".attn", self._norm(name + ".ln_q", q), self._norm(name + ".ln_kv", kv),
                                        allowed, self.cfg["heads"])
            q = q_mid + self._ff(name, q_mid)
        logits_q = self._linear("actor.head", self._norm("actor.ln_final", q))
        # Back to slots [S, N, actions]; masked actions -inf.
        slot_hot = ((q_slot[..., None] == ar_n) & q_valid[..., None]).to(dt)
        logits = torch.einsum("sqn,sqa->sna", slot_hot, logits_q)
        amask = o["action_mask"] > 0
        logits = torch.where(active[..., None] & ~amask, torch.tensor(float("-inf"), dtype=dt), logits)

        # Critic: self-attention over the existing vehicles, pooled by sum / C.
        h = self._linear("critic.in", X0) if self.cfg["critic_d"] != d else X0
        allowed_c = tok_valid[:, None, :].expand(S, T, T) | (~tok_valid[..., None] & first_key)
        for layer in range(self.cfg["layers"]):
            name = f"critic.layer{layer}"
            n = self._norm(name + ".ln_q", h)
            h_mid = h + self._attention(name + ".attn", n, n, allowed_c, self.cfg["critic_heads"])
            h = h_mid + self._ff(name, h_mid)
        pooled = (self._norm("critic.ln_final", h) * tok_valid[..., None].to(dt)).sum(1) / C
        value = self._linear("critic.value", pooled)[:, 0]
        return logits, value, active


def masked_log_probs(logits, action_mask, active):
    """Log-probabilities [S, N, actions] over the allowed actions of the activated slots, 0 elsewhere
    (finite everywhere, so that no NaN reaches the gradients)."""
    allowed = (torch.as_tensor(action_mask) > 0) & active[..., None]
    # Slots without an AV get all actions with logit 0: finite, and multiplied out below.
    z = torch.where(active[..., None], logits, torch.zeros_like(logits))
    lp = torch.log_softmax(torch.where(allowed | ~active[..., None], z, torch.tensor(float("-inf"), dtype=z.dtype)), -1)
    return torch.where(allowed, lp, torch.zeros_like(lp)), allowed


def ppo_loss(model, obs, actions, old_logp_av, old_logp, advantages, value_targets, clip=0.2, value_coef=0.5,
             entropy_coef=0.001, ratio="per_av", policy_scale=1.0, value_scale=1.0):
    """The trainer's PPO loss summed over a batch (rl/nn/ppo_loss.hpp): per sample
    policy_scale * (policy - c_e H) + value_scale * c_v (V - R)^2 with the surrogate clipped per AV
    (ratio="per_av") or for the joint ratio of the sample's AVs ("joint")."""
    logits, value, active = model(obs)
    lp, allowed = masked_log_probs(logits, obs["action_mask"], active)
    dt = lp.dtype
    act = torch.as_tensor(actions).long().clamp(min=0)
    logp_av = lp.gather(2, act[..., None])[..., 0] * active.to(dt)
    entropy = -(lp.exp() * lp * allowed.to(dt)).sum((1, 2))
    A = torch.as_tensor(advantages, dtype=dt)
    if ratio == "per_av":
        r = torch.exp(logp_av - torch.as_tensor(old_logp_av, dtype=dt))
        surr = torch.minimum(r * A[:, None], r.clamp(1 - clip, 1 + clip) * A[:, None])
        policy = -(surr * active.to(dt)).sum(1)
    else:
        r = torch.exp(logp_av.sum(1) - torch.as_tensor(old_logp, dtype=dt))
        policy = -torch.minimum(r * A, r.clamp(1 - clip, 1 + clip) * A)
    verr = value - torch.as_tensor(value_targets, dtype=dt)
    loss = policy_scale * (policy - entropy_coef * entropy) + value_scale * value_coef * verr ** 2
    return loss.sum(), dict(policy=policy, entropy=entropy, value=value, logp_av=logp_av, active=active)
