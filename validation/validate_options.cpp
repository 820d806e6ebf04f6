// validate-against-sumo's options.
#include "validation/validate_options.hpp"

#include <filesystem>

#include "examples/cli_common.hpp"
#include "rl/ppo/loaded_policy.hpp"
#include "sim/common/error.hpp"

namespace fastsim::validation {

namespace fs = std::filesystem;

void add_options(CLI::App& app, Options& o) {
  app.add_option("--map", o.map, "A map name, or all (every map of the maps directory)")->capture_default_str();
  app.add_option("--demand", o.demands, "Input rates, veh/h, comma separated (default: the map's four levels)")
      ->delimiter(',')
      ->check(number_within(1, kMaxDemandVph));
  app.add_option("--episodes", o.episodes, "Evaluation episodes per input rate (1..20)")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "Seconds per episode")
      ->check(number_within(1, kMaxDurationS))
      ->capture_default_str();
  app.add_option("--step-length", o.step_length_s, "Step length in both simulators: 1, 0.5, 0.25 or 0.1")
      ->capture_default_str();
  app.add_option("--cf", o.car_follow, "Car-following model in both: krauss (SUMO's default) or idm")
      ->check(CLI::IsMember({"idm", "krauss"}))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the evaluation episode set (and of SUMO)")
      ->check(seed_number())
      ->capture_default_str();
  app.add_option("--sumo-seed", o.sumo_seed,
                 "SUMO's own random seed (its drivers' dawdling), default --seed: a second run with another one "
                 "measures how much SUMO disagrees with itself on the same episodes (scripts/sumo_noise_floor.py)")
      ->check(integer_within(0, INT64_MAX));
  app.add_option("--out", o.out, "Report directory (created; its cases/ keeps every .rou.xml and log)")
      ->capture_default_str();
  app.add_option("--jobs", o.jobs, "Parallel SUMO processes and fastsim threads (0 = all cores)")
      ->check(thread_count());
  app.add_option("--maps-dir", o.maps_dir,
                 "Directory holding the maps (default: $FASTSIM_MAPS_DIR or the source tree)");
  app.add_flag("--no-plots", o.no_plots, "Skip the plots (python3-matplotlib)");
  app.add_flag("--capacity", o.capacity,
               "Capacity mode: uniform arrivals at each --demand rate (default: the map's levels), --episodes "
               "random streams each, --duration (default 900 s here); writes capacity.md / capacity.csv: "
               "breakdowns per rate, free-flow capacity, congested discharge and capacity drop per bottleneck");
  app.add_option("--controller", o.controller,
                 "nc, or alinea: every case runs without control and with ALINEA metering the map's meter light\n"
                 "(the same controller code in both simulators, each reading its own detectors); alinea.md gives the\n"
                 "gain in each simulator; stagger: the same with the staggered meter (docs/lane_drop_room.md; the\n"
                 "defaults of fastsim-eval --controller stagger, the --stagger-* and ALINEA options; each simulator\n"
                 "reads its own detectors, queues and speeds), stagger.md; policy: see --checkpoint")
      ->check(CLI::IsMember({"nc", "alinea", "stagger", "policy"}))
      ->capture_default_str();
  app.add_option("--checkpoint", o.checkpoint,
                 "A policy of fastsim-train (policy.bin or checkpoint.bin): every case runs without control and with\n"
                 "the policy driving the activated AVs (greedy) in both simulators, each building the state tensors\n"
                 "from its own vehicles; the episodes get the policy's AV share, --map defaults to its map, and\n"
                 "policy.md gives the gain in each simulator with the AVs' action shares");
  app.add_option("--av-share", o.av_share,
                 "Share of AVs in the episodes without a policy (default 0): they drive by the driver model, as the\n"
                 "HVs do unless --conservative-avs (a policy brings its own share)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--conservative-avs", o.conservative_avs,
               "The AVs are SPEC 5's conservative type (lcAssertive 0.1, lcSpeedGain 0, accel 2.0, decel 3.5), in\n"
               "both simulators: the conservative-AV study's no-control cases");
  add_alinea_options(app, o.alinea);
  add_stagger_options(app, o.stagger);
  add_breakdown_options(app, o.breakdown);
  app.add_option("--trace-tensors", o.trace_decisions,
                 "With --checkpoint: each side writes the state tensors of its first K decisions per case\n"
                 "(cases/*.fastsim.tensors.json and *.sumo.tensors.json), to compare what the policy saw in each")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sigma", o.sigma,
                 "Krauss dawdling of every vehicle type in both simulators (default: the types' own, 0.5); 0 makes\n"
                 "the drivers deterministic, for scenes compared step by step")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--trajectories", o.trajectories,
               "Keep the trajectories from both simulators (cases/*.fastsim.fcd.xml and *.sumo.fcd.xml, SUMO's FCD\n"
               "format; fastsim's of the no-control and ALINEA cases) and SUMO's link approaches (*.sumo.links.xml: "
               "each vehicle's announced arrival\n"
               "and leave times and speeds per junction link and step), to find where the two first differ");
  app.add_option("--sumo-case", o.worker_case, "(internal) run one SUMO case file in this process")->group("");
}

Controlled check_options(const CLI::App& app, Options& o) {
  check_step_length(o.step_length_s);
  if (o.capacity && app.count("--duration") == 0) o.duration_s = kCapacityDurationS;
  if (!o.checkpoint.empty()) {
    if (o.controller == "alinea" || o.controller == "stagger")
      throw InputError("--checkpoint runs a policy; leave out --controller " + o.controller);
    o.controller = "policy";
  }
  if (o.controller == "policy" && o.checkpoint.empty()) throw InputError("--controller policy needs --checkpoint FILE");
  if (o.trace_decisions > 0 && o.checkpoint.empty())
    throw InputError("--trace-tensors traces a policy; give --checkpoint");
  if (o.capacity && o.controller != "nc")
    throw InputError("--capacity measures the uncontrolled bottlenecks; leave out --controller");
  if (o.controller == "policy" && (app.count("--av-share") > 0 || o.conservative_avs))
    throw InputError("--checkpoint: the policy brings its own AV share and type; leave out --av-share / --conservative-avs");
  if (o.conservative_avs && o.av_share <= 0) throw InputError("--conservative-avs needs --av-share above 0");
  if (o.capacity && o.av_share > 0)
    throw InputError("--capacity measures the bottlenecks with the map's drivers; leave out --av-share");
  // The staggered meter's recipe, as fastsim-eval --controller stagger has it (every option given wins).
  if (o.controller == "stagger") {
    apply_stagger_defaults(app, o.alinea.params, o.stagger);
    o.stagger.rate = o.alinea.params;
  }
  Controlled c;
  c.av_share = o.av_share;
  c.conservative_avs = o.conservative_avs;
  if (o.controller == "policy") {  // read now: a bad file is a one-line error before any case runs
    o.checkpoint = fs::absolute(o.checkpoint).string();
    const rl::LoadedPolicy p = rl::load_policy(o.checkpoint);
    if (p.run.env.virtual_signals)  // SUMO's side drives AVs by speed caps; it has no virtual signals yet
      throw InputError(o.checkpoint + ": a CVTSC policy (virtual signals); validate-against-sumo runs AV policies only");
    if (app.count("--map") == 0) o.map = p.run.map;
    if (o.map != p.run.map)
      throw InputError(o.checkpoint + ": a policy of map " + p.run.map + "; --map " + o.map + " cannot run it");
    c.av_share = p.run.env.av_share;
    c.conservative_avs = p.run.env.conservative_avs;
  }
  c.controllers = o.controller == "nc" ? std::vector<std::string>{"nc"} : std::vector<std::string>{"nc", o.controller};
  parse_car_follow(o.car_follow);
  return c;
}

}  // namespace fastsim::validation
