// The fastsim side of a case: the same trips as the exported .rou.xml, stepped with the timer around
// the step only, observed after every step like the SUMO side (bottlenecks and breakdown detector).
#include <chrono>
#include <memory>

#include "control/meter.hpp"
#include "control/stagger_meter.hpp"
#include "rl/env.hpp"
#include "rl/ppo/policy.hpp"
#include "rl/vec_env.hpp"
#include "sim/traffic/episode.hpp"
#include "sim/io/fcd_writer.hpp"
#include "sim/metrics/breakdown.hpp"
#include "sim/step/step.hpp"
#include "sim/models/vehicle_type.hpp"
#include "validation/policy_case.hpp"
#include "validation/simulators.hpp"

namespace fastsim::validation {

namespace {

// Every vehicle on the road after a step, to the bottleneck observer (as the SUMO side reports its own).
void observe(BottleneckObserver& bn, const Map& map, const World& w) {
  bn.begin_step();
  for (int s = 0; s < w.capacity; ++s)
    if (w.alive[s]) bn.vehicle(w.trip[s], map.net.lanes[w.lane[s]].edge, w.pos_m[s], w.speed_mps[s]);
  bn.end_step(w.time_s);
}

// What light `tl` shows on each link this step, as SUMO's state letters (the world's per-link signal, so
// that the trace is the light's, not the controller's wish).
std::string shown_state(const World& w, int tl) {
  std::string s;
  for (int link : w.net.traffic_lights[tl].links) {
    const SignalState v = w.link_signal[link];
    s += v == SignalState::Green ? 'G' : v == SignalState::Yellow ? 'y' : v == SignalState::Red ? 'r' : 'O';
  }
  return s;
}

void fill_result(CaseResult& r, const World& w, BottleneckObserver& bn, const BreakdownDetector& brk, double wall_s) {
  r.simulator = "fastsim";
  r.version = "fastsim 0.1.0";
  r.inserted_s = w.trips.inserted_s;
  r.exit_s = w.trips.exit_s;
  r.stats = w.stats;
  r.bottlenecks = bn.take();
  r.breakdown = {brk.first_bottleneck(), brk.first_onset_s()};
  r.step_wall_s = wall_s;
}

// The policy drives the activated AVs through the env, as fastsim-eval does, on the case's very trips.
CaseResult run_policy_case(const CaseSpec& c, const rl::RlMap& map, const RouteTable& routes,
                           const std::vector<TripSpec>& trips) {
  const rl::LoadedPolicy policy = rl::load_policy(c.checkpoint);
  const rl::EnvConfig cfg = policy_env_config(policy, c);
  rl::Env env(map, routes, cfg);
  env.reset_with(eval_episode(cfg.episodes, c.demand_vph, c.episode), trips, episode_rng_seed(c.seed, c.episode));
  rl::BatchBuffers obs(1, env.C(), env.N());
  std::vector<int32_t> actions(env.N(), -1);
  nn::SampleCache<float> cache;
  BottleneckObserver bn(map.scenario.bottlenecks, static_cast<int>(trips.size()));
  BreakdownDetector brk(map.net, map.scenario, c.breakdown);
  TensorTrace trace(c.trace_decisions);
  CaseResult r;
  double wall = 0.0;
  for (bool done = false; !done;) {
    env.observe(obs.view().at(0));
    trace.add(env.world().time_s, obs.view().at(0), env.C(), env.N());
    rl::act(*policy.model, policy.params.data(), rl::sample_view(obs.view().at(0), env.C(), env.N()), cache, nullptr,
            actions.data());
    count_decisions(actions.data(), env.N(), r.action_counts);
    const auto t0 = std::chrono::steady_clock::now();
    done = env.step(actions.data()).truncated;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    observe(bn, map, env.world());
    brk.observe(env.world(), c.step_length_s);  // the policy decides every step (policy_env_config)
  }
  fill_result(r, env.world(), bn, brk, wall);  // wall: the env's steps (simulation and actions), not the network
  trace.write(tensor_trace_path(c, "fastsim"));
  return r;
}

}  // namespace

CaseResult run_fastsim_case(const CaseSpec& c, const rl::RlMap& map, const RouteTable& routes,
                            const std::vector<TripSpec>& trips) {
  if (c.controller == "policy") return run_policy_case(c, map, routes, trips);
  SimConfig cfg;
  cfg.step_length_s = c.step_length_s;
  cfg.car_follow = parse_car_follow(c.car_follow);
  cfg.sigma = c.sigma;
  World w(map.net, map.scenario, routes, cfg);
  w.reset(trips, episode_rng_seed(c.seed, c.episode));  // as fastsim-run: the same Krauss dawdling
  BottleneckObserver obs(map.scenario.bottlenecks, static_cast<int>(trips.size()));
  BreakdownDetector brk(map.net, map.scenario, c.breakdown);
  std::unique_ptr<control::AlineaMeter> alinea;
  std::unique_ptr<control::StaggerMeter> stagger;
  StepHooks* meter = nullptr;
  if (c.controller == "alinea")
    meter = (alinea = std::make_unique<control::AlineaMeter>(map, c.alinea, c.step_length_s, c.alinea_detector_edge,
                                                             c.alinea_detector_pos_m)).get();
  if (c.controller == "stagger")
    meter = (stagger = std::make_unique<control::StaggerMeter>(map, case_stagger_params(c), c.step_length_s,
                                                               c.alinea_detector_edge, c.alinea_detector_pos_m)).get();
  std::vector<StaggerStep> light;  // what the stagger's light showed, per step
  double wall = 0.0;
  std::unique_ptr<FcdWriter> fcd;
  if (c.trajectories) fcd = std::make_unique<FcdWriter>(c.rou_file + ".fastsim.fcd.xml");
  while (w.time_s < c.duration_s - 1e-9) {
    if (meter) meter->before_step(w);
    if (stagger)
      light.push_back({w.time_s, shown_state(w, stagger->light()), stagger->guarding(),
                       stagger->controller().step_cycle_s()});
    const auto t0 = std::chrono::steady_clock::now();
    const double t_step = w.time_s;
    step(w);
    if (meter) meter->after_step(w);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (fcd) fcd->write_step(w, t_step);  // outside the timed part: the speed ratio stays the simulator's
    observe(obs, map, w);
    brk.observe(w, c.step_length_s);
  }
  CaseResult r;
  fill_result(r, w, obs, brk, wall);
  if (alinea) write_alinea_trace(c, "fastsim", alinea->alinea());
  if (stagger) {
    write_alinea_trace(c, "fastsim", stagger->alinea());
    write_stagger_trace(c, "fastsim", light);
  }
  if (fcd) fcd->finish();
  return r;
}

}  // namespace fastsim::validation
