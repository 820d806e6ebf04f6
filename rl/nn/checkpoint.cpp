// Binary checkpoint format (little-endian, as written by this machine).
#include "rl/nn/checkpoint.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"

namespace fastsim::nn {
namespace {

constexpr char kMagic[8] = {'F', 'S', 'I', 'M', 'C', 'K', 'P', 'T'};


struct Writer {
  std::vector<uint8_t> bytes;
  void raw(const void* p, size_t n) {
    const uint8_t* b = static_cast<const uint8_t*>(p);
    bytes.insert(bytes.end(), b, b + n);
  }
  void u32(uint32_t v) { raw(&v, sizeof v); }
  void u64(uint64_t v) { raw(&v, sizeof v); }
  void i64(int64_t v) { raw(&v, sizeof v); }
  void floats(const std::vector<float>& v) { raw(v.data(), v.size() * sizeof(float)); }
};

struct Reader {
  const std::vector<uint8_t>& bytes;
  size_t pos = 0;
  const std::string& path;
  void need(size_t n) {
    // pos <= size always; pos + n could wrap around for a length field near 2^64.
    if (n > bytes.size() - pos) throw InputError(path + ": checkpoint is truncated");
  }
  void raw(void* p, size_t n) {
    need(n);
    if (n == 0) return;  // an empty tensor: its data() may be null, and memcpy(null, ..., 0) is undefined
    std::memcpy(p, bytes.data() + pos, n);
    pos += n;
  }
  uint32_t u32() {
    uint32_t v;
    raw(&v, sizeof v);
    return v;
  }
  uint64_t u64() {
    uint64_t v;
    raw(&v, sizeof v);
    return v;
  }
  int64_t i64() {
    int64_t v;
    raw(&v, sizeof v);
    return v;
  }
  std::vector<float> floats(uint64_t n) {
    if (n > bytes.size() / sizeof(float)) throw InputError(path + ": checkpoint is truncated");
    std::vector<float> v(n);
    raw(v.data(), n * sizeof(float));
    return v;
  }
};

}  // namespace

void save_checkpoint(const std::string& path, const Checkpoint& c) {
  Writer w;
  w.raw(kMagic, sizeof kMagic);
  w.u32(kCheckpointVersion);
  const ModelConfig& m = c.model;
  for (int v : {m.features, m.actions, m.d, m.heads, m.ff, m.layers, static_cast<int>(m.variant), m.critic_d,
                m.critic_ff, m.critic_heads})
    w.u32(static_cast<uint32_t>(v));
  w.u32(static_cast<uint32_t>(c.tensors.size()));
  for (const TensorSpec& t : c.tensors) {
    w.u32(static_cast<uint32_t>(t.name.size()));
    w.raw(t.name.data(), t.name.size());
    w.u32(static_cast<uint32_t>(t.rows));
    w.u32(static_cast<uint32_t>(t.cols));
  }
  w.u64(c.params.size());
  w.floats(c.params);
  const bool has_adam = !c.adam.m.empty();
  w.u32(has_adam ? 1 : 0);
  if (has_adam) {
    w.i64(c.adam.step);
    w.floats(c.adam.m);
    w.floats(c.adam.v);
  }
  w.u64(c.extra.size());
  w.raw(c.extra.data(), c.extra.size());
  w.u64(checkpoint_checksum(w.bytes.data(), w.bytes.size()));
  AtomicFile file(path);
  file.stream().write(reinterpret_cast<const char*>(w.bytes.data()), static_cast<std::streamsize>(w.bytes.size()));
  file.commit();
}

uint64_t checkpoint_checksum(const uint8_t* data, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

Checkpoint load_checkpoint(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a checkpoint file (a run directory holds policy.bin and "
                     "checkpoint.bin)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open checkpoint");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read checkpoint");
  return parse_checkpoint(bytes, path);
}

Checkpoint parse_checkpoint(const std::vector<uint8_t>& bytes, const std::string& path) {
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw InputError(path + ": not a fastsim checkpoint (bad magic)");
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (checkpoint_checksum(bytes.data(), bytes.size() - 8) != stored)
    throw InputError(path + ": checkpoint checksum mismatch (truncated or corrupted file)");
  Reader r{bytes, sizeof kMagic, path};
  const uint32_t version = r.u32();
  if (version < 1 || version > kCheckpointVersion)
    throw InputError(path + ": checkpoint format version " + std::to_string(version) + ", expected 1 to " +
                     std::to_string(kCheckpointVersion));
  Checkpoint c;
  c.model.features = static_cast<int>(r.u32());
  c.model.actions = static_cast<int>(r.u32());
  c.model.d = static_cast<int>(r.u32());
  c.model.heads = static_cast<int>(r.u32());
  c.model.ff = static_cast<int>(r.u32());
  c.model.layers = static_cast<int>(r.u32());
  const uint32_t variant = r.u32();
  if (variant > 1) throw InputError(path + ": unknown actor variant " + std::to_string(variant));
  c.model.variant = static_cast<ActorVariant>(variant);
  if (version >= 2) {
    c.model.critic_d = static_cast<int>(r.u32());
    c.model.critic_ff = static_cast<int>(r.u32());
  }
  if (version >= 3) c.model.critic_heads = static_cast<int>(r.u32());
  if (const std::string problem = model_config_problem(c.model); !problem.empty())
    throw InputError(path + ": checkpoint of an impossible model: " + problem);
  const uint32_t n_tensors = r.u32();
  size_t offset = 0;
  for (uint32_t k = 0; k < n_tensors; ++k) {
    TensorSpec t;
    const uint32_t len = r.u32();
    if (len > 4096) throw InputError(path + ": implausible tensor name length");
    t.name.resize(len);
    r.raw(t.name.data(), len);
    t.rows = static_cast<int>(r.u32());
    t.cols = static_cast<int>(r.u32());
    t.offset = offset;
    offset += t.size();
    c.tensors.push_back(t);
  }
  const uint64_t n = r.u64();
  if (n != offset) throw InputError(path + ": parameter count does not match the tensor shapes");
  c.params = r.floats(n);
  if (r.u32() == 1) {
    c.adam.step = r.i64();
    c.adam.m = r.floats(n);
    c.adam.v = r.floats(n);
  }
  const uint64_t extra = r.u64();
  r.need(extra);
  c.extra.assign(bytes.begin() + static_cast<long>(r.pos), bytes.begin() + static_cast<long>(r.pos + extra));
  r.pos += extra;
  if (r.pos + 8 != bytes.size()) throw InputError(path + ": trailing bytes in checkpoint");
  return c;
}

void check_matches(const Checkpoint& c, const std::string& path, const ModelConfig& m, const ParamLayout& layout) {
  const ModelConfig& k = c.model;
  if (k.features != m.features || k.actions != m.actions || k.d != m.d || k.heads != m.heads || k.ff != m.ff ||
      k.layers != m.layers || k.variant != m.variant || k.critic_width() != m.critic_width() ||
      k.critic_ff_size() != m.critic_ff_size() || k.critic_head_count() != m.critic_head_count())
    throw InputError(path + ": checkpoint was written for another model (d=" + std::to_string(k.d) + ", heads=" +
                     std::to_string(k.heads) + ", ff=" + std::to_string(k.ff) + ", layers=" + std::to_string(k.layers) +
                     ", critic " + std::to_string(k.critic_width()) + "/" + std::to_string(k.critic_ff_size()) + " with " +
                     std::to_string(k.critic_head_count()) + " heads" +
                     ", variant " + (k.variant == ActorVariant::DVC ? "dvc" : "cvc") + ")");
  const auto& want = layout.tensors();
  if (want.size() != c.tensors.size()) throw InputError(path + ": checkpoint has a different set of tensors");
  for (size_t i = 0; i < want.size(); ++i)
    if (want[i].name != c.tensors[i].name || want[i].rows != c.tensors[i].rows || want[i].cols != c.tensors[i].cols)
      throw InputError(path + ": tensor '" + c.tensors[i].name + "' does not match the model's '" + want[i].name + "'");
}

}  // namespace fastsim::nn
