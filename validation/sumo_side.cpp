// The SUMO side of a case, through libsumo: the same .net.xml and the exported episode (.rou.xml: same
// vehicles, depart times, routes, vTypes, departLane="best" departSpeed="max"), teleports off, every
// overlap reported as a collision. The only file of the project that includes libsumo.
#include <libsumo/libsumo.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <unordered_set>

#include "control/meter.hpp"
#include "control/stagger_meter.hpp"
#include "rl/activation.hpp"
#include "rl/activation_slots.hpp"
#include "rl/observation.hpp"
#include "rl/ppo/policy.hpp"
#include "rl/vec_env.hpp"
#include "sim/metrics/breakdown.hpp"
#include "sim/models/vehicle_type.hpp"
#include "validation/policy_case.hpp"

#include "sim/common/error.hpp"
#include "validation/simulators.hpp"

namespace fastsim::validation {

bool sumo_available() { return true; }

std::string sumo_version() { return "linked with libsumo"; }

namespace {

int trip_id(const std::string& vehicle_id, int num_trips) {
  // The exported routes name vehicle k "k"; anything else is not ours.
  try {
    size_t used = 0;
    const int k = std::stoi(vehicle_id, &used);
    if (used == vehicle_id.size() && k >= 0 && k < num_trips) return k;
  } catch (const std::exception&) {
  }
  throw InvariantError("SUMO reports a vehicle '" + vehicle_id + "' that is not a trip of the episode");
}

// ALINEA's detectors as SUMO induction loops (E1), in an additional file beside the routes.
std::vector<std::string> write_meter_detectors(const control::MeterSite& site, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write the ALINEA detector file");
  out << "<additional>\n";
  std::vector<std::string> ids;
  for (const std::string& lane : site.detector_lanes) {
    ids.push_back("alinea_" + lane);
    out << "  <inductionLoop id=\"" << ids.back() << "\" lane=\"" << lane << "\" pos=\"" << site.detector_pos_m
        << "\" period=\"3600\" file=\"NUL\"/>\n";
  }
  out << "</additional>\n";
  out.close();  // a write error shows at the flush
  if (!out) throw InputError(path + ": cannot write the ALINEA detector file");
  return ids;
}

// SUMO's lane-change modes (TraCI): the default 1621 (strategic, cooperative, speed gain and keep right
// as the model decides; TraCI requests respecting others' gaps), 0 on a map whose drivers make no lane
// changes of their own (Scenario::own_lane_changes), and for an activated AV 1797: strategic and
// cooperative changes only, which the policy's lane actions complete (SPEC 5), and its requests made only
// into gaps safe for others without adapting its own speed (bits 8-9 = 3), as fastsim's request is: the
// default's 2 would brake the AV to make a gap, and 80 % conservative AVs asking for the left lane would
// then slow the whole right lane.
constexpr int kDefaultLaneChangeMode = 1621;
constexpr int kNoOwnChangesLaneChangeMode = 0;
constexpr int kActivatedLaneChangeMode = 1797;

int drivers_lane_change_mode(const Scenario& sc) {
  return sc.own_lane_changes ? kDefaultLaneChangeMode : kNoOwnChangesLaneChangeMode;
}
constexpr int kSignalBlinkerRight = 1, kSignalBlinkerLeft = 2;  // bits of Vehicle::getSignals

// The policy driving SUMO's activated AVs: every step the same vehicle table as fastsim's env reports
// (state rows in lane order, the same activation zones and stable slots), the same tensors and network,
// and the actions through TraCI with the env's semantics.
class SumoPolicyDriver {
 public:
  SumoPolicyDriver(const CaseSpec& c, const rl::RlMap& map, const std::vector<TripSpec>& trips)
      : map_(map),
        routes_(build_route_table(map.net, map.scenario)),
        trips_(trips),
        policy_(rl::load_policy(c.checkpoint)),
        cfg_(policy_env_config(policy_, c)),
        zones_(rl::build_activation_map(map.net, map.rl)),
        slots_(map.rl.max_avs_N),
        obs_(1, map.rl.max_vehicles_C, map.rl.max_avs_N),
        actions_(map.rl.max_avs_N, -1),
        xy_(map.rl.max_vehicles_C),
        own_max_mps_(trips.size(), 0.0),
        commands_(trips.size()),
        trace_(c.trace_decisions),
        trace_path_(tensor_trace_path(c, "sumo")) {
    slots_.reset(static_cast<int>(trips.size()));
  }

  // Before the step that starts at time t: activation, observation, the network, the actions.
  void act(double t, const std::vector<double>& inserted_s, std::array<long long, 6>& counts) {
    table_.clear();
    for (const std::string& id : libsumo::Vehicle::getIDList()) {
      const int k = trip_id(id, static_cast<int>(trips_.size()));
      const auto lane = map_.net.lane_by_id.find(libsumo::Vehicle::getLaneID(id));
      if (lane == map_.net.lane_by_id.end())
        throw InvariantError("SUMO vehicle " + id + " is on lane '" + libsumo::Vehicle::getLaneID(id) +
                             "', which the map's network does not have");
      Row r;
      r.key = k;
      r.v.lane = lane->second;
      r.v.pos_m = libsumo::Vehicle::getLanePosition(id);
      r.v.speed_mps = libsumo::Vehicle::getSpeed(id);
      const int sig = libsumo::Vehicle::getSignals(id);
      r.v.turn_signal = (sig & kSignalBlinkerLeft) ? +1 : (sig & kSignalBlinkerRight) ? -1 : 0;
      r.v.is_av = trips_[k].kind != VehicleKind::Human;
      r.v.av_age_s = r.v.is_av ? t - inserted_s[k] : 0.0;
      r.v.route = trips_[k].route;
      table_.push_back(r);
    }
    // fastsim's state rows: lanes in index order, each from its back to its front.
    std::sort(table_.begin(), table_.end(), [](const Row& a, const Row& b) {
      return a.v.lane != b.v.lane ? a.v.lane < b.v.lane : a.v.pos_m < b.v.pos_m;
    });
    candidates_.clear();
    for (const Row& r : table_) candidates_.push_back({r.key, r.v.is_av, zones_.active(r.v.lane, r.v.pos_m)});
    present_.clear();
    for (const Row& r : table_) present_.insert(r.key);
    before_.resize(slots_.size());
    for (int s = 0; s < slots_.size(); ++s) before_[s] = slots_.key(s);
    slots_.update(candidates_, released_, activated_);
    for (int s : released_) {  // back to the default driver, if still on the road
      const int k = before_[s];
      if (!present_.count(k)) continue;
      const std::string id = std::to_string(k);
      libsumo::Vehicle::setMaxSpeed(id, own_max_mps_[k]);
      libsumo::Vehicle::setLaneChangeMode(id, drivers_lane_change_mode(map_.scenario));
      if (commands_[k].until_s >= 0.0) libsumo::Vehicle::changeLane(id, libsumo::Vehicle::getLaneIndex(id), 0.0);
      end_command(id, k);
    }
    // fastsim's request (World::lc_request_dir) is a direction that lasts until it expires or the change
    // is made; TraCI's changeLane is a lane index that persists across edges. So: a request ends when it
    // expires, or once the AV is on another lane of the same edge (made: TraCI's is cancelled); on a new
    // edge it asks again for the lane beside the AV in the same direction, if there is one.
    for (const Row& r : table_) {
      Command& c = commands_[r.key];
      if (c.until_s < 0.0) continue;
      const std::string id = std::to_string(r.key);
      const std::string lane = libsumo::Vehicle::getLaneID(id);
      if (t + 1e-9 >= c.until_s) {
        end_command(id, r.key);
      } else if (lane == c.lane || libsumo::Vehicle::getRoadID(id).rfind(':', 0) == 0) {
        continue;  // not yet made, or inside a junction (asked again on the next edge)
      } else if (libsumo::Vehicle::getRoadID(id) == c.edge) {
        libsumo::Vehicle::changeLane(id, libsumo::Vehicle::getLaneIndex(id), 0.0);
        end_command(id, r.key);
      } else if (!request_change(id, r.key, c.dir, c.until_s - t, t)) {
        end_command(id, r.key);
      }
    }
    for (const rl::SlotActivation& a : activated_) {
      const int k = slots_.key(a.slot);
      const std::string id = std::to_string(k);
      own_max_mps_[k] = libsumo::Vehicle::getMaxSpeed(id);
      libsumo::Vehicle::setLaneChangeMode(id, kActivatedLaneChangeMode);
    }
    views_.clear();
    for (Row& r : table_) {
      r.v.av_slot = -1;
      views_.push_back(r.v);
    }
    for (int s = 0; s < slots_.size(); ++s)
      if (slots_.key(s) >= 0)
        for (size_t n = 0; n < table_.size(); ++n)
          if (table_[n].key == slots_.key(s)) views_[n].av_slot = s;
    const rl::ObsView o = obs_.view().at(0);
    rl::build_observation(map_, routes_, views_.data(), static_cast<int>(views_.size()), cfg_.obs_range_m, o,
                          xy_.data());
    trace_.add(t, o, obs_.C, obs_.N);
    rl::act(*policy_.model, policy_.params.data(), rl::sample_view(o, obs_.C, obs_.N), cache_, nullptr,
            actions_.data());
    count_decisions(actions_.data(), obs_.N, counts);
    for (int s = 0; s < slots_.size(); ++s) {
      const int a = actions_[s];
      if (a < 0 || slots_.key(s) < 0) continue;
      apply(std::to_string(slots_.key(s)), slots_.key(s), a, t);
    }
  }

  void finish() const { trace_.write(trace_path_); }

 private:
  struct Row {
    int key = -1;
    rl::VehicleView v;
  };

  // The env's semantics (rl/env.cpp): a speed action caps the speed at its fraction of the AV's own
  // allowed speed (driver) or of the lane's limit (limit), full speed with `driver` lifts the cap; a lane
  // action requests a change to the neighbouring lane for the request duration, safety rules untouched
  // but judged with the default driver's lcAssertive while the request lasts (SPEC 5: the controller's
  // command, not the conservative driver's hesitance).
  void apply(const std::string& id, int k, int a, double t) {
    if (a == rl::kActionLeft || a == rl::kActionRight) {
      request_change(id, k, a == rl::kActionLeft ? +1 : -1, cfg_.lane_change_request_s, t);
      return;
    }
    const double fraction = rl::kSpeedActionFractions[a - rl::kFirstSpeedAction];
    const double limit = libsumo::Lane::getMaxSpeed(libsumo::Vehicle::getLaneID(id));
    if (cfg_.speed_reference == rl::SpeedReference::Driver)
      libsumo::Vehicle::setMaxSpeed(id, a == rl::kFullSpeedAction
                                            ? own_max_mps_[k]
                                            : fraction * limit * libsumo::Vehicle::getSpeedFactor(id));
    else
      libsumo::Vehicle::setMaxSpeed(id, fraction * limit);
  }

  double type_assertive(int k) const { return types_[static_cast<int>(trips_[k].kind)].lc_assertive; }
  // Asks SUMO for the lane beside the AV in direction dir (+1 left) for duration_s, judged with the
  // default driver's lcAssertive; false if there is no such lane.
  bool request_change(const std::string& id, int k, int dir, double duration_s, double t) {
    const std::string edge = libsumo::Vehicle::getRoadID(id);
    const int target = libsumo::Vehicle::getLaneIndex(id) + dir;
    if (target < 0 || target >= libsumo::Edge::getLaneNumber(edge)) return false;
    libsumo::Vehicle::changeLane(id, target, duration_s);
    if (type_assertive(k) != kCommandedLcAssertive && commands_[k].until_s < 0.0)
      libsumo::Vehicle::setParameter(id, "laneChangeModel.lcAssertive", std::to_string(kCommandedLcAssertive));
    commands_[k] = {t + duration_s, dir, libsumo::Vehicle::getLaneID(id), edge};
    return true;
  }
  void end_command(const std::string& id, int k) {
    if (commands_[k].until_s < 0.0) return;
    if (type_assertive(k) != kCommandedLcAssertive)
      libsumo::Vehicle::setParameter(id, "laneChangeModel.lcAssertive", std::to_string(type_assertive(k)));
    commands_[k] = {};
  }

  // A lane request in force: until when, its direction, and the lane and edge the AV was on when asked.
  struct Command {
    double until_s = -1.0;
    int dir = 0;
    std::string lane, edge;
  };

  const rl::RlMap& map_;
  const RouteTable routes_;
  const std::vector<TripSpec>& trips_;
  const rl::LoadedPolicy policy_;
  const rl::EnvConfig cfg_;
  const rl::ActivationMap zones_;
  rl::ActivationSlots slots_;
  rl::BatchBuffers obs_;
  std::vector<int32_t> actions_;
  std::vector<Point> xy_;
  std::vector<double> own_max_mps_;  // per trip: its vType's max speed, restored when a cap is lifted
  std::vector<Command> commands_;    // per trip
  const std::array<VehicleType, kNumVehicleKinds> types_ = vehicle_types();
  nn::SampleCache<float> cache_;
  std::vector<Row> table_;
  std::vector<rl::VehicleView> views_;
  std::vector<rl::SlotCandidate> candidates_;
  std::unordered_set<int> present_;
  std::vector<int> before_;  // each slot's key before this step's update
  std::vector<int> released_;
  std::vector<rl::SlotActivation> activated_;
  TensorTrace trace_;
  std::string trace_path_;
};


// The meter of an ALINEA or a stagger case on SUMO: the same law (control/alinea.hpp, or
// control/stagger.hpp's controller) and site as fastsim's meter, reading SUMO's loops, lanes and
// vehicles and setting SUMO's light per link.
class SumoMeter {
 public:
  SumoMeter(const CaseSpec& c, const Map& map) : case_(c) {
    if (c.controller == "alinea") {
      if (*control::alinea_params_problem(c.alinea))
        throw InputError(std::string("ALINEA: ") + control::alinea_params_problem(c.alinea));
      alinea_ = std::make_unique<control::Alinea>(c.alinea);
      site_.meter = control::meter_site(map, c.step_length_s, c.alinea_detector_edge, c.alinea_detector_pos_m);
    } else {
      site_ = control::stagger_site(map, c.step_length_s, c.alinea_detector_edge, c.alinea_detector_pos_m);
      const control::StaggerParams p = case_stagger_params(c);
      stagger_ = std::make_unique<control::StaggerController>(control::make_stagger_controller(p, site_));
      queue_zone_m_ = p.queue_zone_m;
      for (int lane : site_.queue_lanes) queue_lanes_.push_back(map.net.lanes[lane].id);
      for (int lane : site_.guard_lanes) guard_lanes_.push_back(map.net.lanes[lane].id);
    }
    const std::string det = c.rou_file + ".det.xml";
    loops_ = write_meter_detectors(site_.meter, det);
    args_ = {"--additional-files", det};
  }
  const std::vector<std::string>& sumo_args() const { return args_; }

  // Before the step that starts at time t: the light.
  void before_step(double t) {
    const std::string& light = site_.meter.light_id;
    if (alinea_) {
      libsumo::TrafficLight::setRedYellowGreenState(light, control::meter_state(alinea_->light(t), site_.meter.links));
      return;
    }
    if (queue_length_m_.empty())  // SUMO's own lane lengths, read once the simulation runs
      for (const std::string& lane : queue_lanes_) queue_length_m_.push_back(libsumo::Lane::getLength(lane));
    libsumo::TrafficLight::setRedYellowGreenState(light, stagger_->before_step([&](int link) { return queued(link); }));
    // What SUMO's light now shows, read back from SUMO.
    steps_.push_back({t, libsumo::TrafficLight::getRedYellowGreenState(light), stagger_->guarding(),
                      stagger_->step_cycle_s()});
  }

  // After a step of dt: the loops' occupancy and, for the stagger, the guard's speeds.
  void after_step(double dt) {
    double occ = 0.0;
    for (const std::string& id : loops_) occ += libsumo::InductionLoop::getLastStepOccupancy(id);
    occ /= static_cast<double>(loops_.size());
    if (alinea_) {
      alinea_->observe(occ, dt);
      return;
    }
    double sum = 0.0;
    int n = 0;
    if (stagger_->guard_on())
      for (const std::string& lane : guard_lanes_)
        for (const std::string& id : libsumo::Lane::getLastStepVehicleIDs(lane))
          if (libsumo::Vehicle::getLanePosition(id) >= site_.meter.detector_pos_m) {
            sum += libsumo::Vehicle::getSpeed(id);
            ++n;
          }
    stagger_->after_step(occ, sum, n, dt);
  }

  void finish() const {
    write_alinea_trace(case_, "sumo", alinea_ ? *alinea_ : stagger_->alinea());
    if (stagger_) write_stagger_trace(case_, "sumo", steps_);
  }

 private:
  int queued(int link) const {
    const double from = queue_length_m_[link] - queue_zone_m_;
    int n = 0;
    for (const std::string& id : libsumo::Lane::getLastStepVehicleIDs(queue_lanes_[link]))
      n += libsumo::Vehicle::getLanePosition(id) >= from;
    return n;
  }

  const CaseSpec& case_;
  control::StaggerSite site_;
  std::unique_ptr<control::Alinea> alinea_;
  std::unique_ptr<control::StaggerController> stagger_;
  double queue_zone_m_ = 0.0;
  std::vector<std::string> queue_lanes_, guard_lanes_;
  std::vector<double> queue_length_m_;
  std::vector<std::string> loops_;
  std::vector<std::string> args_;
  std::vector<StaggerStep> steps_;
};

// The breakdown detector on SUMO's vehicles: fastsim's zones (the same lanes by id, the same from_m),
// each zone's mean speed read from libsumo after every step and fed to the same rule.
class SumoBreakdown {
 public:
  SumoBreakdown(const Map& map, const BreakdownParams& p) {
    for (const std::vector<BreakdownZone>& zone : breakdown_zones(map.net, map.scenario, p)) {
      std::vector<ZoneLane> lanes;
      for (const BreakdownZone& z : zone) lanes.push_back({map.net.lanes[z.lane].id, z.from_m});
      zones_.push_back(lanes);
      rules_.emplace_back(p);
    }
  }

  // After the step of dt that ended at time t.
  void after_step(double t, double dt) {
    for (size_t b = 0; b < zones_.size(); ++b) {
      double sum = 0.0;
      int n = 0;
      for (const ZoneLane& z : zones_[b])
        for (const std::string& id : libsumo::Lane::getLastStepVehicleIDs(z.id))
          if (libsumo::Vehicle::getLanePosition(id) >= z.from_m) {
            sum += libsumo::Vehicle::getSpeed(id);
            ++n;
          }
      rules_[b].observe(n > 0 ? sum / n : 0.0, n, t, dt);
    }
  }

  CaseBreakdown result() const {
    const int b = first_breakdown(rules_);
    return {b, b < 0 ? -1.0 : rules_[b].onset_s()};
  }

 private:
  struct ZoneLane {
    std::string id;
    double from_m;
  };
  std::vector<std::vector<ZoneLane>> zones_;  // per bottleneck
  std::vector<BreakdownRule> rules_;
};

}  // namespace

CaseResult run_sumo_case(const CaseSpec& c, const rl::RlMap& map, const std::vector<TripSpec>& trips) {
  const int num_trips = static_cast<int>(trips.size());
  const std::string dt = std::to_string(c.step_length_s);
  std::unique_ptr<SumoMeter> meter;
  if (c.controller == "alinea" || c.controller == "stagger") meter = std::make_unique<SumoMeter>(c, map);
  try {
    std::vector<std::string> args = {"sumo", "-n", map.net_file, "-r", c.rou_file, "--begin", "0", "--end",
                                std::to_string(c.duration_s), "--step-length", dt, "--seed", std::to_string(c.sumo_seed),
                                // teleports are not modelled in fastsim, so SUMO's are switched off;
                                // a collision is an overlap, as in fastsim
                                "--time-to-teleport", "-1", "--collision.action", "warn", "--collision.mingap-factor",
                                "0", "--xml-validation", "never", "--no-step-log", "true", "--no-warnings", std::getenv("FASTSIM_SUMO_WARNINGS") ? "false" : "true",
                                "--duration-log.disable", "true"};
    if (meter) args.insert(args.end(), meter->sumo_args().begin(), meter->sumo_args().end());
    if (c.trajectories)
      args.insert(args.end(), {"--fcd-output", c.rou_file + ".sumo.fcd.xml", "--link-output", c.rou_file + ".sumo.links.xml"});
    libsumo::Simulation::start(args);
  } catch (const std::exception& e) {
    throw InputError(c.rou_file + ": SUMO refused the case: " + e.what());
  }
  std::cout.unsetf(std::ios::fixed);  // SUMO switches std::cout to fixed, 2 decimals
  std::cout.precision(6);

  CaseResult r;
  r.simulator = "sumo";
  r.version = libsumo::Simulation::getVersion().second;
  r.inserted_s.assign(num_trips, -1.0);
  r.exit_s.assign(num_trips, -1.0);
  BottleneckObserver obs(map.scenario.bottlenecks, num_trips);
  SumoBreakdown brk(map, c.breakdown);
  std::unique_ptr<SumoPolicyDriver> driver;
  if (c.controller == "policy") driver = std::make_unique<SumoPolicyDriver>(c, map, trips);
  const long long steps = static_cast<long long>(c.duration_s / c.step_length_s + 0.5);
  for (long long k = 0; k < steps; ++k) {
    if (driver) driver->act(libsumo::Simulation::getTime(), r.inserted_s, r.action_counts);
    if (meter) meter->before_step(libsumo::Simulation::getTime());
    const auto t0 = std::chrono::steady_clock::now();
    libsumo::Simulation::step();
    r.step_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (meter) meter->after_step(c.step_length_s);
    const double t = libsumo::Simulation::getTime();
    for (const std::string& id : libsumo::Simulation::getDepartedIDList()) {
      r.inserted_s[trip_id(id, num_trips)] = t - c.step_length_s;  // inserted at the start of the step
      // SUMO inserts after the lane changes of a step, so the mode holds from the vehicle's first one.
      if (!map.scenario.own_lane_changes) libsumo::Vehicle::setLaneChangeMode(id, kNoOwnChangesLaneChangeMode);
    }
    for (const std::string& id : libsumo::Simulation::getArrivedIDList()) r.exit_s[trip_id(id, num_trips)] = t;
    r.stats.collisions += static_cast<long long>(libsumo::Simulation::getCollisions().size());
    obs.begin_step();
    for (const std::string& id : libsumo::Vehicle::getIDList()) {
      const double v = libsumo::Vehicle::getSpeed(id);
      r.stats.speed_sum_mps += v;
      ++r.stats.vehicle_steps;
      obs.vehicle(trip_id(id, num_trips), map.net.edge_index(libsumo::Vehicle::getRoadID(id)),
                  libsumo::Vehicle::getLanePosition(id), v);
    }
    obs.end_step(t);
    brk.after_step(t, c.step_length_s);
  }
  libsumo::Simulation::close();
  if (driver) driver->finish();
  if (meter) meter->finish();
  r.bottlenecks = obs.take();
  r.breakdown = brk.result();
  return r;
}

}  // namespace fastsim::validation
