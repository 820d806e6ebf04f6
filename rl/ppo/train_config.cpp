// The training configuration: its checks (validated) and its run.json (de)serialisation.
#include "rl/ppo/train_config.hpp"

#include <cmath>
#include <string>
#include <tuple>

#include "rl/nn/actor_critic.hpp"
#include "sim/common/error.hpp"

namespace fastsim::rl {

nlohmann::json to_json(const TrainConfig& c) {
  nlohmann::json j;
  j["format"] = kRunFormat;
  j["map"] = c.map;
  j["seed"] = c.seed;
  j["iterations"] = c.iterations;
  j["envs"] = c.envs;
  j["steps"] = c.steps;
  j["epochs"] = c.epochs;
  j["minibatches"] = c.minibatches;
  j["gamma"] = c.gamma;
  j["lambda"] = c.lambda;
  j["checkpoint_every"] = c.checkpoint_every;
  j["stagger_starts"] = c.stagger_starts;
  j["value_norm"] = c.value_norm;
  j["target_kl"] = c.target_kl;
  j["init_full_speed_prob"] = c.init_full_speed_prob;
  j["collapse_guard"] = {
      {"on", c.collapse.on}, {"margin_pct", c.collapse.margin_pct}, {"patience", c.collapse.patience}};
  j["env"] = {{"av_share", c.env.av_share},
              {"conservative_avs", c.env.conservative_avs},
              {"obs_range_m", c.env.obs_range_m},
              {"eta_b", c.env.eta_b},
              {"eta_a", c.env.eta_a},
              {"reward_form", c.env.reward_form == RewardForm::PerVehicle ? "per_vehicle" : "paper"},
              {"decision_interval_s", c.env.decision_interval_s},
              {"lane_change_request_s", c.env.lane_change_request_s},
              {"speed_actions", c.env.speed_reference == SpeedReference::Driver ? "driver" : "limit"},
              {"episode_duration_s", c.env.episodes.duration_s},
              {"flow_variation", c.env.episodes.flow_variation},
              {"split_variation", c.env.episodes.split_variation},
              {"train_episodes", c.env.episodes.train_size},
              {"step_length_s", c.env.sim.step_length_s},
              {"car_follow_model", car_follow_name(c.env.sim.car_follow)}};
  // Written only for CVTSC runs: the runs of AV policies read as they did before the option.
  if (c.env.virtual_signals) j["env"]["virtual_signals"] = true;
  j["model"] = {{"d", c.model.d},
                {"critic_d", c.model.critic_d},
                {"critic_ff", c.model.critic_ff},
                {"critic_heads", c.model.critic_heads},
                {"heads", c.model.heads},
                {"ff", c.model.ff},
                {"layers", c.model.layers},
                {"variant", c.model.variant == nn::ActorVariant::DVC ? "dvc" : "cvc"}};
  j["adam"] = {{"lr", c.adam.lr},
               {"beta1", c.adam.beta1},
               {"beta2", c.adam.beta2},
               {"eps", c.adam.eps},
               {"max_grad_norm", c.adam.max_grad_norm}};
  j["ppo"] = {{"clip", c.ppo.clip},
              {"value_coef", c.ppo.value_coef},
              {"entropy_coef", c.ppo.entropy_coef},
              {"persist", c.ppo.persist},
              {"kl_coef", c.ppo.kl_coef},
              {"kl_reference", c.kl_reference},
              {"kl_adapt_target", c.kl_adapt_target},
              {"ratio", c.ppo.ratio == nn::RatioForm::PerAv ? "per_av" : "joint"}};
  j["teacher"] = {{"rule", c.teacher.rule.name.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.teacher.rule.name)},
                  {"iterations", c.teacher.iterations},
                  {"relabel_iterations", c.teacher.relabel_iterations},
                  {"select_episodes", c.teacher.select_episodes},
                  {"select_by", c.teacher.select_by},
                  {"hold_edge", c.teacher.rule.hold.hold_edge},
                  {"hold_density_edge", c.teacher.rule.hold.density_edge},
                  {"hold_on", c.teacher.rule.hold.on},
                  {"hold_off", c.teacher.rule.hold.off},
                  {"hold_seen", c.teacher.rule.hold.seen},
                  {"hold_follow", c.teacher.rule.hold.follow},
                  {"yield_within_m", c.teacher.rule.yield.within_m},
                  {"yield_max_hold_s", c.teacher.rule.yield.max_hold_s},
                  {"yield_waiting_s", c.teacher.rule.yield.waiting_s},
                  {"av_stagger_rate_vph", c.teacher.rule.stagger.rate_vph}};
  auto or_null = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  j["schedules"] = {{"lr_final", or_null(c.lr_final)},
                    {"entropy_coef_final", or_null(c.entropy_coef_final)},
                    {"kl_coef_final", or_null(c.kl_coef_final)}};
  return j;
}

TrainConfig train_config_from_json(const nlohmann::json& j, const std::string& src) {
  TrainConfig c;
  // A number field: null (what an infinite value serialises to) or text is named, not a type_error.
  auto num = [&](const nlohmann::json& obj, const char* key) {
    const nlohmann::json& v = obj.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw InputError(src + ": " + key + " must be a finite number, got " + v.dump());
    return v.get<double>();
  };
  try {
    if (!j.contains("format") || j.at("format") != kRunFormat)
      throw InputError(src + ": written by another version of fastsim-train (run format " +
                       (j.contains("format") ? j.at("format").dump() : std::string("1")) + ", this one reads " +
                       std::to_string(kRunFormat) + "); start a new run");
    c.map = j.at("map").get<std::string>();
    c.seed = json_integer<uint64_t>(j.at("seed"), src + ": seed");
    c.iterations = json_integer<int>(j.at("iterations"), src + ": iterations");
    c.envs = json_integer<int>(j.at("envs"), src + ": envs");
    c.steps = json_integer<int>(j.at("steps"), src + ": steps");
    c.epochs = json_integer<int>(j.at("epochs"), src + ": epochs");
    c.minibatches = json_integer<int>(j.at("minibatches"), src + ": minibatches");
    c.gamma = num(j, "gamma");
    c.lambda = num(j, "lambda");
    c.checkpoint_every = json_integer<int>(j.at("checkpoint_every"), src + ": checkpoint_every");
    c.stagger_starts = j.value("stagger_starts", false);  // runs from before it: aligned starts
    c.value_norm = j.at("value_norm").get<bool>();
    c.target_kl = num(j, "target_kl");
    c.init_full_speed_prob = num(j, "init_full_speed_prob");
    const auto& g = j.at("collapse_guard");
    c.collapse.on = g.at("on").get<bool>();
    c.collapse.margin_pct = num(g, "margin_pct");
    c.collapse.patience = json_integer<int>(g.at("patience"), src + ": patience");
    const auto& e = j.at("env");
    c.env.av_share = num(e, "av_share");
    c.env.conservative_avs = e.at("conservative_avs").get<bool>();
    c.env.obs_range_m = num(e, "obs_range_m");
    c.env.eta_b = num(e, "eta_b");
    c.env.eta_a = num(e, "eta_a");
    auto one_of = [&](const nlohmann::json& obj, const char* key, std::initializer_list<const char*> allowed) {
      const std::string v = obj.at(key).get<std::string>();
      for (const char* a : allowed)
        if (v == a) return v;
      throw InputError(src + ": unknown " + key + " '" + v + "'");
    };
    c.env.reward_form = one_of(e, "reward_form", {"per_vehicle", "paper"}) == "paper" ? RewardForm::Paper
                                                                                      : RewardForm::PerVehicle;
    c.env.virtual_signals = e.contains("virtual_signals") && e.at("virtual_signals").get<bool>();
    c.env.decision_interval_s = num(e, "decision_interval_s");
    c.env.lane_change_request_s = num(e, "lane_change_request_s");
    // Runs from before the choice: fractions of the lane's limit.
    c.env.speed_reference = e.contains("speed_actions") && one_of(e, "speed_actions", {"limit", "driver"}) == "driver"
                                ? SpeedReference::Driver
                                : SpeedReference::Limit;
    c.env.episodes.duration_s = num(e, "episode_duration_s");
    c.env.episodes.flow_variation = num(e, "flow_variation");
    c.env.episodes.split_variation = num(e, "split_variation");
    c.env.episodes.train_size = json_integer<int>(e.at("train_episodes"), src + ": train_episodes");
    c.env.sim.step_length_s = num(e, "step_length_s");
    c.env.sim.car_follow = parse_car_follow(e.at("car_follow_model").get<std::string>());
    const auto& m = j.at("model");
    c.model.d = json_integer<int>(m.at("d"), src + ": d");
    c.model.heads = json_integer<int>(m.at("heads"), src + ": heads");
    c.model.ff = json_integer<int>(m.at("ff"), src + ": ff");
    // Runs from before the critic had its own size: a critic of the actor's size (0).
    c.model.critic_d = m.contains("critic_d") ? json_integer<int>(m.at("critic_d"), src + ": critic_d") : 0;
    c.model.critic_ff = m.contains("critic_ff") ? json_integer<int>(m.at("critic_ff"), src + ": critic_ff") : 0;
    // Runs from before the critic had its own heads: the actor's (0).
    c.model.critic_heads =
        m.contains("critic_heads") ? json_integer<int>(m.at("critic_heads"), src + ": critic_heads") : 0;
    c.model.layers = json_integer<int>(m.at("layers"), src + ": layers");
    c.model.variant = one_of(m, "variant", {"dvc", "cvc"}) == "cvc" ? nn::ActorVariant::CVC : nn::ActorVariant::DVC;
    const auto& a = j.at("adam");
    c.adam.lr = num(a, "lr");
    c.adam.beta1 = num(a, "beta1");
    c.adam.beta2 = num(a, "beta2");
    c.adam.eps = num(a, "eps");
    c.adam.max_grad_norm = num(a, "max_grad_norm");
    const auto& p = j.at("ppo");
    c.ppo.clip = num(p, "clip");
    c.ppo.value_coef = num(p, "value_coef");
    c.ppo.entropy_coef = num(p, "entropy_coef");
    c.ppo.persist = p.contains("persist") ? num(p, "persist") : 0.0;  // runs from before persistent exploration: none
    // Runs from before the KL penalty: none.
    c.ppo.kl_coef = p.contains("kl_coef") ? num(p, "kl_coef") : 0.0;
    c.kl_reference = p.contains("kl_reference") ? one_of(p, "kl_reference", {"rollout", "student"}) : "rollout";
    c.kl_adapt_target = p.contains("kl_adapt_target") ? num(p, "kl_adapt_target") : 0.0;
    c.ppo.ratio = one_of(p, "ratio", {"per_av", "joint"}) == "joint" ? nn::RatioForm::Joint : nn::RatioForm::PerAv;
    // Runs from before the teacher: none.
    if (j.contains("teacher")) {
      const auto& t = j.at("teacher");
      c.teacher.rule.name = t.at("rule").is_null() ? std::string() : t.at("rule").get<std::string>();
      c.teacher.iterations = json_integer<int>(t.at("iterations"), src + ": teacher iterations");
      c.teacher.relabel_iterations =
          t.contains("relabel_iterations") ? json_integer<int>(t.at("relabel_iterations"), src + ": relabel iterations")
                                           : 0;
      // Runs from before the student selection: none.
      c.teacher.select_episodes =
          t.contains("select_episodes") ? json_integer<int>(t.at("select_episodes"), src + ": teacher select_episodes") : 0;
      c.teacher.select_by = t.value("select_by", std::string("throughput"));  // runs from before it: throughput
      c.teacher.rule.hold.hold_edge = t.at("hold_edge").get<std::string>();
      c.teacher.rule.hold.density_edge = t.at("hold_density_edge").get<std::string>();
      c.teacher.rule.hold.on = num(t, "hold_on");
      c.teacher.rule.hold.off = num(t, "hold_off");
      c.teacher.rule.hold.seen = t.value("hold_seen", false);
      // Runs from before the yield rule: its defaults (unused by their av-hold teachers).
      c.teacher.rule.hold.follow = t.value("hold_follow", false);
      c.teacher.rule.yield.within_m = t.value("yield_within_m", c.teacher.rule.yield.within_m);
      c.teacher.rule.yield.max_hold_s = t.value("yield_max_hold_s", c.teacher.rule.yield.max_hold_s);
      c.teacher.rule.yield.waiting_s = t.value("yield_waiting_s", c.teacher.rule.yield.waiting_s);
      c.teacher.rule.stagger.rate_vph = t.value("av_stagger_rate_vph", c.teacher.rule.stagger.rate_vph);
    }
    // Runs from before the schedules: constant.
    if (j.contains("schedules")) {
      auto final_of = [&](const char* key) -> std::optional<double> {
        const auto& v = j.at("schedules").at(key);
        if (v.is_null()) return std::nullopt;
        return num(j.at("schedules"), key);
      };
      c.lr_final = final_of("lr_final");
      c.entropy_coef_final = final_of("entropy_coef_final");
      if (j.at("schedules").contains("kl_coef_final")) c.kl_coef_final = final_of("kl_coef_final");
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(src + ": malformed run description: " + e.what());
  }
  // What a file says is checked as the options are: an edited or damaged value is named, not run.
  try {
    return validated(c);
  } catch (const InputError& e) {
    throw InputError(src + ": " + e.what());
  }
}

std::string run_difference(const TrainConfig& a, const TrainConfig& b) {
  nlohmann::json ja = to_json(a), jb = to_json(b);
  // The budget may grow on resume (its linear schedules stretch with it); everything else is the run.
  ja.erase("iterations");
  jb.erase("iterations");
  for (auto it = ja.begin(); it != ja.end(); ++it) {
    const auto other = jb.find(it.key());
    if (other == jb.end()) return it.key();
    if (it->is_object()) {
      for (auto f = it->begin(); f != it->end(); ++f)
        if (!other->contains(f.key()) || other->at(f.key()) != *f)
          return it.key() + "." + f.key() + " " + f->dump() + " vs " +
                 (other->contains(f.key()) ? other->at(f.key()).dump() : "none");
      if (other->size() != it->size()) return it.key();
    } else if (*it != *other) {
      return it.key() + " " + it->dump() + " vs " + other->dump();
    }
  }
  return ja.size() == jb.size() ? std::string() : std::string("the set of settings");
}

// Checked before anything is built (the environments and buffers are sized from it) or written.
TrainConfig validated(TrainConfig c) {
  auto fail = [](const std::string& m) { throw InputError(m); };
  // Bounds far beyond any sensible run, far below sizes that overflow or exhaust memory.
  constexpr int kMaxEnvs = 1024, kMaxSteps = 1000000;
  if (c.iterations < 1) fail("--iterations must be positive");
  if (c.envs < 1 || c.envs > kMaxEnvs) fail("--envs must be in [1, " + std::to_string(kMaxEnvs) + "]");
  if (c.steps < 1 || c.steps > kMaxSteps) fail("--steps must be in [1, " + std::to_string(kMaxSteps) + "]");
  const double dur = c.env.episodes.duration_s;
  if (!(std::isfinite(dur) && dur >= c.env.decision_interval_s && dur <= 1e7))
    fail("--episode-duration must be a finite number of seconds in [one decision (" +
         std::to_string(c.env.decision_interval_s) + " s), 1e7], got " + std::to_string(dur));
  if (!(c.ppo.clip > 0 && c.ppo.clip < 1)) fail("--clip must be in (0, 1)");
  if (!(c.ppo.persist >= 0 && c.ppo.persist < 1)) fail("--persist must be in [0, 1)");
  if (!(c.adam.max_grad_norm >= 0 && std::isfinite(c.adam.max_grad_norm)))
    fail("--max-grad-norm must be a finite number >= 0 (0: no clipping)");
  if (!(c.ppo.value_coef >= 0 && std::isfinite(c.ppo.value_coef)) ||
      !(c.ppo.entropy_coef >= 0 && std::isfinite(c.ppo.entropy_coef)))
    fail("--vf-coef and --ent-coef must be finite numbers >= 0");
  if (!std::isfinite(c.env.eta_a) || !std::isfinite(c.env.eta_b)) fail("--eta-a and --eta-b must be finite numbers");
  if (!(c.adam.beta1 >= 0 && c.adam.beta1 < 1 && c.adam.beta2 >= 0 && c.adam.beta2 < 1 && c.adam.eps > 0))
    fail("Adam needs beta1, beta2 in [0, 1) and eps > 0");
  if (c.epochs < 1 || c.minibatches < 1) fail("--epochs and --minibatches must be positive");
  if (c.minibatches > c.envs * c.steps) fail("more minibatches than samples per iteration");
  if (!(c.gamma > 0 && c.gamma <= 1) || !(c.lambda >= 0 && c.lambda <= 1))
    fail("gamma must be in (0, 1], lambda in [0, 1]");
  if (!(c.adam.lr > 0 && std::isfinite(c.adam.lr))) fail("--lr must be a finite number > 0");
  if (c.lr_final && !(*c.lr_final > 0 && std::isfinite(*c.lr_final))) fail("--lr-final must be a finite number > 0");
  if (c.entropy_coef_final && !(*c.entropy_coef_final >= 0 && std::isfinite(*c.entropy_coef_final)))
    fail("--ent-coef-final must be a finite number >= 0");
  if (!(c.ppo.kl_coef >= 0 && std::isfinite(c.ppo.kl_coef))) fail("--kl-coef must be a finite number >= 0");
  if (c.kl_coef_final && !(*c.kl_coef_final >= 0 && std::isfinite(*c.kl_coef_final)))
    fail("--kl-coef-final must be a finite number >= 0");
  if (!(c.kl_adapt_target >= 0 && std::isfinite(c.kl_adapt_target)))
    fail("--kl-adapt-target must be a finite number >= 0 (0: a fixed or scheduled coefficient)");
  if (c.kl_reference != "rollout" && c.kl_reference != "student") fail("--kl-reference must be rollout or student");
  if (c.kl_adapt_target > 0 && (c.ppo.kl_coef <= 0 || c.kl_coef_final))
    fail("--kl-adapt-target adapts --kl-coef: it needs --kl-coef > 0 and no --kl-coef-final");
  if ((c.kl_coef_final || c.kl_reference == "student") && c.ppo.kl_coef <= 0)
    fail("--kl-coef-final and --kl-reference student need a KL penalty: --kl-coef > 0");
  if (c.ppo.kl_coef > 0 && c.kl_reference == "student" &&
      (c.teacher.total() == 0 || c.iterations <= c.teacher.total()))
    fail("--kl-reference student needs a student and PPO after it: --teacher-iterations or "
         "--teacher-relabel-iterations > 0, and --iterations beyond them");
  if (!(c.env.av_share > 0 && c.env.av_share <= 1)) fail("--av-share must be in (0, 1]: the policy needs AVs");
  constexpr double kMaxObsRangeM = 100000;  // far beyond every map; inf would be written as null
  if (!(c.env.obs_range_m > 0 && c.env.obs_range_m <= kMaxObsRangeM))
    fail("--obs-range must be a finite number in (0, " + std::to_string(static_cast<int>(kMaxObsRangeM)) + "] m");
  // The rollout buffers hold ~40 kB per sample on lane_drop (C x N masks, C x 8 features): ~1.3 GB.
  constexpr int kMaxSamples = 32768;
  if (static_cast<long long>(c.envs) * c.steps > kMaxSamples)
    fail("--envs x --steps (" + std::to_string(static_cast<long long>(c.envs) * c.steps) +
         " samples per iteration) must be at most " + std::to_string(kMaxSamples));
  // The network's activations of a minibatch grow with C x width per sample: 4 x the paper's width
  // still fits in a few GB, 64 x (--d 4096) did not.
  constexpr int kMaxWidth = 256, kMaxHeads = 64, kMaxLayers = 16;
  for (const auto& [name, v, hi] : {std::tuple<const char*, int, int>{"--d", c.model.d, kMaxWidth},
                                    {"ff", c.model.ff, 4 * kMaxWidth},
                                    {"--critic-d", c.model.critic_d, kMaxWidth},
                                    {"--critic-ff", c.model.critic_ff, 4 * kMaxWidth},
                                    {"--heads", c.model.heads, kMaxHeads},
                                    {"--critic-heads", c.model.critic_heads, kMaxHeads},
                                    {"layers", c.model.layers, kMaxLayers}})
    if (v > hi) fail(std::string(name) + " must be at most " + std::to_string(hi) + ", got " + std::to_string(v));
  if (c.checkpoint_every > c.iterations)
    fail("--checkpoint-every (" + std::to_string(c.checkpoint_every) + ") must be at most --iterations (" +
         std::to_string(c.iterations) + "): the run would end without a checkpoint");
  if (!(c.init_full_speed_prob > 0 && c.init_full_speed_prob < 1)) fail("--init-full-speed-prob must be in (0, 1)");
  if (!(std::isfinite(c.target_kl) && c.target_kl >= 0)) fail("--target-kl must be a finite number >= 0 (0: never)");
  if (!(c.collapse.margin_pct >= 0 && c.collapse.margin_pct <= 100) || c.collapse.patience < 1)
    fail("--collapse-margin must be in [0, 100] points and --collapse-patience positive");
  const double episode_steps = c.env.episodes.duration_s / c.env.decision_interval_s;
  if (std::fabs(episode_steps - std::round(episode_steps)) > 1e-9)
    fail("--decision-interval (" + std::to_string(c.env.decision_interval_s) +
         " s) must divide --episode-duration (" + std::to_string(dur) + " s)");
  const double per_ckpt = static_cast<double>(c.steps) * c.checkpoint_every;
  if (c.checkpoint_every < 1) fail("--checkpoint-every must be positive");
  if (!c.stagger_starts && std::fmod(per_ckpt, episode_steps) != 0.0)
    fail("--checkpoint-every x --steps (" + std::to_string(static_cast<long long>(per_ckpt)) +
         ") must be a multiple of the episode length (" + std::to_string(static_cast<long long>(episode_steps)) +
         " decisions), so that checkpoints fall where every episode has just ended (or --stagger-starts)");
  const std::string& rule = c.teacher.rule.name;
  if (rule != "" && !is_av_rule(rule)) fail("--teacher must be none, " + av_rule_list());
  if ((rule == "signal-yield") != (c.env.virtual_signals && !rule.empty()))
    fail(rule == "signal-yield" ? "--teacher signal-yield sets virtual signals: it teaches --controller cvtsc"
                                : "--teacher " + rule + " is a rule for activated AVs; --controller cvtsc learns from signal-yield");
  if (c.teacher.iterations < 0 || c.teacher.relabel_iterations < 0)
    fail("--teacher-iterations and --teacher-relabel-iterations must be >= 0");
  if (rule.empty() && c.teacher.total() > 0)
    fail("--teacher-iterations and --teacher-relabel-iterations need --teacher " + av_rule_list());
  constexpr int kMaxSelectEpisodes = 100;
  if (c.teacher.select_episodes < 0 || c.teacher.select_episodes > kMaxSelectEpisodes)
    fail("--teacher-select-episodes must be in [0, " + std::to_string(kMaxSelectEpisodes) + "]");
  if (c.teacher.select_by != "throughput" && c.teacher.select_by != "t_wait")
    fail("--teacher-select-by must be throughput or t_wait");
  if (c.teacher.select_episodes > 0 && c.teacher.relabel_iterations == 0 && c.iterations <= c.teacher.total())
    fail("--teacher-select-episodes needs policies to choose from: --teacher-relabel-iterations > 0 (the relabelled "
         "students) or --iterations beyond the imitation (PPO's checkpoints)");
  if (const std::string problem = nn::model_config_problem(c.model); !problem.empty())
    throw InputError("model: " + problem);
  return c;
}

}  // namespace fastsim::rl
