// Test fixtures.
#include "tests/test_helpers.hpp"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>

namespace fastsim::test {

namespace {
// Owns the scratch directory; its destructor runs at exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "fastsim_tests.XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a scratch directory under " + pattern);
    dir_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};
}  // namespace

std::string scratch_path(const std::string& name) {
  static ScratchDir scratch;
  return scratch.dir() + "/" + name;
}

const LoadedMap& loaded_map(const std::string& name) {
  static std::map<std::string, std::unique_ptr<LoadedMap>> cache;
  static std::mutex mu;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<LoadedMap>();
    slot->map = rl::load_rl_map(name, FASTSIM_TEST_MAPS_DIR);
    slot->routes = build_route_table(slot->map.net, slot->map.scenario);
  }
  return *slot;
}

SimConfig idm_config() {
  SimConfig c;
  c.car_follow = CarFollowModel::Idm;
  return c;
}

std::unique_ptr<World> empty_world(const std::string& map, SimConfig cfg) {
  const LoadedMap& m = loaded_map(map);
  return std::make_unique<World>(m.map.net, m.map.scenario, m.routes, cfg);
}

int lane_index(const World& w, const std::string& lane_id) { return w.net.lane_by_id.at(lane_id); }

int route_index(const World& w, const std::string& route_id) {
  for (size_t r = 0; r < w.sc.routes.size(); ++r)
    if (w.sc.routes[r].id == route_id) return static_cast<int>(r);
  return -1;
}

double min_lane_gap(const World& w) {
  double g = std::numeric_limits<double>::infinity();
  for (const auto& lv : w.lane_vehicles)
    for (size_t k = 1; k < lv.size(); ++k) g = std::min(g, w.pos_m[lv[k]] - w.length_m[lv[k]] - w.pos_m[lv[k - 1]]);
  return g;
}

uint64_t state_hash(const World& w) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  };
  for (int i = 0; i < w.capacity; ++i) {
    if (!w.alive[i]) continue;
    mix(&w.trip[i], sizeof(int));
    mix(&w.lane[i], sizeof(int));
    mix(&w.back_lane[i], sizeof(int));
    mix(&w.pos_m[i], sizeof(double));
    mix(&w.speed_mps[i], sizeof(double));
  }
  for (double e : w.trips.exit_s) mix(&e, sizeof(double));
  for (double e : w.trips.inserted_s) mix(&e, sizeof(double));
  return h;
}

}  // namespace fastsim::test
