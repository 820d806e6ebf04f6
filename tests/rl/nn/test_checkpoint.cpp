// Checkpoints: an exact round trip, and every kind of damage rejected with the file named.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "rl/nn/checkpoint.hpp"
#include "sim/common/error.hpp"
#include "tests/test_helpers.hpp"

using namespace fastsim;
using namespace fastsim::nn;

namespace {

Checkpoint make_checkpoint(const ActorCritic<float>& model) {
  Checkpoint c;
  c.model = model.config();
  c.tensors = model.layout().tensors();
  c.params.resize(model.num_params());
  model.init(c.params.data(), 3);
  c.adam.resize(model.num_params());
  for (size_t i = 0; i < c.adam.m.size(); ++i) {
    c.adam.m[i] = 1e-3f * static_cast<float>(i % 17);
    c.adam.v[i] = 1e-6f * static_cast<float>(i % 13);
  }
  c.adam.step = 42;
  c.extra = {1, 2, 3, 250, 0, 7};
  return c;
}

std::vector<char> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_all(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

TEST_CASE("checkpoint round trip is exact", "[unit][checkpoint]") {
  ActorCritic<float> model(ModelConfig{});
  const Checkpoint c = make_checkpoint(model);
  const std::string path = fastsim::test::scratch_path("roundtrip.ckpt");
  save_checkpoint(path, c);
  const Checkpoint r = load_checkpoint(path);
  CHECK(r.params == c.params);
  CHECK(r.adam.m == c.adam.m);
  CHECK(r.adam.v == c.adam.v);
  CHECK(r.adam.step == 42);
  CHECK(r.extra == c.extra);
  CHECK_NOTHROW(check_matches(r, path, model.config(), model.layout()));
  std::remove(path.c_str());
}

TEST_CASE("damaged or mismatched checkpoints are rejected", "[unit][checkpoint]") {
  ActorCritic<float> model(ModelConfig{});
  const std::string path = fastsim::test::scratch_path("damaged.ckpt");
  save_checkpoint(path, make_checkpoint(model));
  const std::vector<char> good = read_all(path);

  std::vector<char> truncated(good.begin(), good.begin() + good.size() / 2);
  write_all(path, truncated);
  CHECK_THROWS_WITH(load_checkpoint(path), Catch::Contains(path) && Catch::Contains("checksum"));

  std::vector<char> flipped = good;
  flipped[flipped.size() / 3] ^= 0x10;
  write_all(path, flipped);
  CHECK_THROWS_WITH(load_checkpoint(path), Catch::Contains("corrupted"));

  std::vector<char> magic = good;
  magic[0] = 'X';
  write_all(path, magic);
  CHECK_THROWS_WITH(load_checkpoint(path), Catch::Contains("bad magic"));

  write_all(path, std::vector<char>(3, 'F'));
  CHECK_THROWS_AS(load_checkpoint(path), InputError);

  write_all(path, good);
  ModelConfig other;
  other.d = 32;
  ActorCritic<float> small(other);
  CHECK_THROWS_WITH(check_matches(load_checkpoint(path), path, small.config(), small.layout()),
                    Catch::Contains("another model"));
  ModelConfig cvc;
  cvc.variant = ActorVariant::CVC;
  ActorCritic<float> cvc_model(cvc);
  CHECK_THROWS_WITH(check_matches(load_checkpoint(path), path, cvc_model.config(), cvc_model.layout()),
                    Catch::Contains("variant dvc"));
  CHECK_THROWS_WITH(load_checkpoint("/nonexistent/x.ckpt"), Catch::Contains("cannot open"));
  std::remove(path.c_str());
}

TEST_CASE("the critic's heads are part of the checkpoint; a version 2 file has the actor's", "[unit][checkpoint]") {
  ModelConfig m;
  m.critic_d = 32;
  m.critic_ff = 64;
  m.critic_heads = 2;
  ActorCritic<float> model(m);
  const std::string path = fastsim::test::scratch_path("heads.ckpt");
  save_checkpoint(path, make_checkpoint(model));
  const Checkpoint r = load_checkpoint(path);
  CHECK(r.model.critic_heads == 2);
  CHECK_NOTHROW(check_matches(r, path, model.config(), model.layout()));
  ModelConfig four = m;
  four.critic_heads = 0;  // the actor's 4: same tensors, another model
  ActorCritic<float> four_model(four);
  CHECK_THROWS_WITH(check_matches(r, path, four_model.config(), four_model.layout()),
                    Catch::Contains("another model") && Catch::Contains("2 heads"));

  // The same file as version 2 wrote it: no critic_heads field after critic_d and critic_ff.
  const std::vector<char> v3 = read_all(path);
  std::vector<uint8_t> v2(v3.begin(), v3.end());
  const size_t version_at = 8, heads_at = 8 + 4 + 9 * 4;  // magic, version, 9 model fields
  const uint32_t two = 2;
  std::memcpy(v2.data() + version_at, &two, 4);
  v2.erase(v2.begin() + static_cast<long>(heads_at), v2.begin() + static_cast<long>(heads_at + 4));
  const uint64_t sum = checkpoint_checksum(v2.data(), v2.size() - 8);
  std::memcpy(v2.data() + v2.size() - 8, &sum, 8);
  const Checkpoint old = parse_checkpoint(v2, path);
  CHECK(old.model.critic_heads == 0);
  CHECK(old.model.critic_head_count() == 4);
  CHECK(old.params == r.params);
  CHECK_NOTHROW(check_matches(old, path, four_model.config(), four_model.layout()));
  std::remove(path.c_str());
}

TEST_CASE("a length field near 2^64 behind a valid checksum is 'truncated', not a crash", "[unit][checkpoint]") {
  ActorCritic<float> model(ModelConfig{});
  Checkpoint c = make_checkpoint(model);
  c.extra.clear();
  const std::string path = fastsim::test::scratch_path("wrap.ckpt");
  save_checkpoint(path, c);
  const std::vector<char> file = read_all(path);
  std::vector<uint8_t> bytes(file.begin(), file.end());
  // The file ends with [u64 extra length = 0][u64 checksum]: a length that wraps pos + n around.
  const uint64_t huge = ~uint64_t(0) - 15;
  std::memcpy(bytes.data() + bytes.size() - 16, &huge, 8);
  const uint64_t sum = checkpoint_checksum(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  CHECK_THROWS_WITH(parse_checkpoint(bytes, path), Catch::Contains("truncated"));
  std::remove(path.c_str());
}
