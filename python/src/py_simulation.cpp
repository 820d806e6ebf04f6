// fastsim.Simulation: the simulator without RL, as fastsim-run runs it (the same episodes, seeds and
// metrics), stepped from Python: the vehicle table as NumPy columns, the metrics, FCD export.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/src/py_common.hpp"
#include "sim/common/error.hpp"
#include "sim/common/rng_streams.hpp"
#include "sim/io/fcd_writer.hpp"
#include "sim/metrics/metrics.hpp"
#include "sim/net/route_table.hpp"
#include "sim/net/scenario.hpp"
#include "sim/step/step.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/traffic/episodes.hpp"

namespace fastsim::py {
namespace {

struct SimOptions {
  std::string map, split, car_follow, fcd, maps_dir;
  double demand_vph = 0, duration_s = 1200, av_share = 0, step_length_s = 1;
  int episode = 0;
  uint64_t seed = 1;
  bool conservative_avs = false;
};

// The map, routes and world in one place: the world holds const& to the others.
struct SimState {
  Map map;
  RouteTable routes;
  std::unique_ptr<World> world;
};

class Simulation {
 public:
  explicit Simulation(const SimOptions& o) : o_(o) {
    if (!(std::isfinite(o.demand_vph) && o.demand_vph >= 0)) throw InputError("demand must be a finite rate >= 0 veh/h");
    if (!(std::isfinite(o.duration_s) && o.duration_s > 0 && o.duration_s <= 86400))
      throw InputError("duration must be in (0, 86400] s");
    if (!(o.av_share >= 0 && o.av_share <= 1)) throw InputError("av_share must be within [0, 1]");
    if (o.episode < 0 || o.episode >= 10000) throw InputError("episode must be in [0, 10000)");
    check_step_length(o.step_length_s);
    SimConfig cfg;
    cfg.step_length_s = o.step_length_s;
    cfg.car_follow = parse_car_follow(o.car_follow);
    s_.map = load_map(o.map, maps_dir(o.maps_dir));
    s_.routes = build_route_table(s_.map.net, s_.map.scenario);
    const Scenario& sc = s_.map.scenario;
    EpisodeSetConfig set;
    set.seed = o.seed;
    set.duration_s = o.duration_s;
    set.av_share = o.av_share;
    set.conservative_avs = o.conservative_avs;
    std::vector<TripSpec> trips;
    // As fastsim-run draws them, so that the same options give the same episode.
    if (o.split == "constant") {
      Rng rng(o.seed, rng_streams::kConstantArrivalsBase + static_cast<uint64_t>(o.episode));
      trips = constant_demand(sc, {o.demand_vph, o.duration_s, o.av_share, o.conservative_avs}, rng);
    } else if (o.split == "eval") {
      generate_episode(sc, set, eval_episode(set, o.demand_vph, o.episode), trips);
    } else if (o.split == "train") {
      const auto& levels = sc.demand_levels_vph;
      const auto it = std::find(levels.begin(), levels.end(), o.demand_vph);
      if (it == levels.end()) throw InputError("training episodes have the map's input rates only");
      const int index = static_cast<int>(it - levels.begin()) + o.episode * static_cast<int>(levels.size());
      generate_episode(sc, set, train_episode(sc, set, index), trips);
    } else {
      throw InputError("split must be eval, train or constant, got '" + o.split + "'");
    }
    s_.world = std::make_unique<World>(s_.map.net, s_.map.scenario, s_.routes, cfg);
    s_.world->reset(trips, episode_rng_seed(o.seed, o.episode));
    if (!o.fcd.empty()) fcd_ = std::make_unique<FcdWriter>(o.fcd);
  }

  // Simulates up to `steps` steps (fewer at the end of the episode); returns whether it has ended.
  bool step(int steps) {
    World& w = *s_.world;
    {
      pyb::gil_scoped_release release;
      for (int k = 0; k < steps && !done(); ++k) {
        const double t = w.time_s;
        fastsim::step(w);
        if (fcd_) fcd_->write_step(w, t);
      }
    }
    if (done()) finish_fcd();
    return done();
  }

  bool done() const { return s_.world->time_s >= o_.duration_s - 1e-9; }
  double time_s() const { return s_.world->time_s; }

  // The vehicles on the road, one entry per vehicle in each column (copies).
  pyb::dict vehicles() const {
    const World& w = *s_.world;
    std::vector<int> slots;
    for (int i = 0; i < w.capacity; ++i)
      if (w.alive[i]) slots.push_back(i);
    const pyb::ssize_t n = static_cast<pyb::ssize_t>(slots.size());
    pyb::array_t<int32_t> id(n), lane(n), route(n);
    pyb::array_t<uint8_t> type(n);
    pyb::array_t<double> pos(n), speed(n);
    for (pyb::ssize_t k = 0; k < n; ++k) {
      const int i = slots[k];
      id.mutable_at(k) = w.trip[i];
      lane.mutable_at(k) = w.lane[i];
      route.mutable_at(k) = w.route[i];
      type.mutable_at(k) = w.kind[i];
      pos.mutable_at(k) = w.pos_m[i];
      speed.mutable_at(k) = w.speed_mps[i];
    }
    pyb::dict d;
    d["id"] = id;          // the trip index: stable for the vehicle's whole trip
    d["lane"] = lane;      // index into lane_ids
    d["position"] = pos;   // m, of the front along the lane
    d["speed"] = speed;    // m/s
    d["type"] = type;      // 0 human, 1 AV, 2 conservative AV
    d["route"] = route;    // index into route_ids
    return d;
  }

  pyb::dict metrics() const {
    MetricsAccumulator acc;
    acc.add(*s_.world, s_.world->time_s);
    const Metrics m = acc.result();
    pyb::dict d;
    d["scheduled"] = m.scheduled;
    d["released"] = m.released;
    d["waiting_at_end"] = m.waiting_at_end;
    d["on_road_at_end"] = m.on_road_at_end;
    d["throughput_pct"] = m.throughput_pct;
    d["outflow_vph"] = m.outflow_vph;
    d["t_wait_s"] = m.t_wait_s;
    d["travel_time_median_s"] = m.travel_time_s.median;
    d["travel_time_q25_s"] = m.travel_time_s.q25;
    d["travel_time_q75_s"] = m.travel_time_s.q75;
    d["mean_speed_mps"] = m.mean_speed_mps;
    d["mean_delay_s"] = m.mean_delay_s;
    d["collisions"] = m.collisions;
    d["dead_end_overruns"] = m.dead_end_overruns;
    d["throughput_by_group_pct"] = m.throughput_by_group_pct;
    return d;
  }

  std::vector<std::string> lane_ids() const {
    std::vector<std::string> ids;
    for (const auto& l : s_.map.net.lanes) ids.push_back(l.id);
    return ids;
  }
  std::vector<std::string> route_ids() const {
    std::vector<std::string> ids;
    for (const auto& r : s_.map.scenario.routes) ids.push_back(r.id);
    return ids;
  }

  void finish_fcd() {
    if (fcd_) fcd_->finish();
    fcd_.reset();
  }

 private:
  SimOptions o_;
  SimState s_;
  std::unique_ptr<FcdWriter> fcd_;
};

}  // namespace

void bind_simulation(pyb::module_& m) {
  pyb::class_<Simulation>(m, "Simulation", "The simulator without RL, with the episodes of fastsim-run.")
      .def(pyb::init([](const std::string& map, double demand, int episode, uint64_t seed, const std::string& cf,
                        double duration, double av_share, bool conservative, const std::string& split,
                        double step_length, const std::optional<std::string>& fcd, const std::string& maps_dir) {
             SimOptions o;
             o.map = map;
             o.demand_vph = demand;
             o.episode = episode;
             o.seed = seed;
             o.car_follow = cf;
             o.duration_s = duration;
             o.av_share = av_share;
             o.conservative_avs = conservative;
             o.split = split;
             o.step_length_s = step_length;
             o.fcd = fcd.value_or("");
             o.maps_dir = maps_dir;
             return std::make_unique<Simulation>(o);
           }),
           pyb::arg("map"), pyb::arg("demand"), pyb::arg("episode") = 0, pyb::arg("seed") = 1,
           pyb::arg("cf") = "krauss", pyb::arg("duration") = 1200.0, pyb::arg("av_share") = 0.0,
           pyb::arg("conservative_avs") = false, pyb::arg("split") = "eval", pyb::arg("step_length") = 1.0,
           pyb::arg("fcd") = pyb::none(), pyb::arg("maps_dir") = "")
      .def("step", &Simulation::step, pyb::arg("steps") = 1)
      .def("run", [](Simulation& s) { return s.step(std::numeric_limits<int>::max()); })
      .def("vehicles", &Simulation::vehicles)
      .def("metrics", &Simulation::metrics)
      .def("close", &Simulation::finish_fcd)
      .def_property_readonly("done", &Simulation::done)
      .def_property_readonly("time", &Simulation::time_s)
      .def_property_readonly("lane_ids", &Simulation::lane_ids)
      .def_property_readonly("route_ids", &Simulation::route_ids);
}

}  // namespace fastsim::py
