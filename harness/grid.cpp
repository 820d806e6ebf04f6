// Reading the grid file (toml++) and expanding it into jobs.
#include "harness/grid.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "sim/common/error.hpp"
#include "sim/common/limits.hpp"
#include "sim/net/scenario.hpp"

namespace fastsim::harness {
namespace {

// Keys of a table that the grid does not know are errors: a typo must not silently drop a grid axis.
void only_keys(const toml::table& t, const std::set<std::string>& known, const std::string& where) {
  for (const auto& [k, v] : t)
    if (!known.count(std::string(k.str())))
      throw InputError(where + ": unknown key '" + std::string(k.str()) + "'");
}

std::vector<std::string> strings(const toml::node_view<const toml::node>& n, const std::string& where) {
  std::vector<std::string> out;
  if (!n) return out;
  const toml::array* a = n.as_array();
  if (!a) throw InputError(where + " must be an array of strings");
  for (const toml::node& e : *a) {
    const auto s = e.value<std::string>();
    if (!s) throw InputError(where + " must be an array of strings");
    out.push_back(*s);
  }
  return out;
}

template <class I>
std::vector<I> integers(const toml::node_view<const toml::node>& n, const std::string& where, int64_t lo, int64_t hi) {
  std::vector<I> out;
  if (!n) return out;
  const toml::array* a = n.as_array();
  if (!a) throw InputError(where + " must be an array of integers");
  for (const toml::node& e : *a) {
    const auto v = e.value_exact<int64_t>();
    if (!v || *v < lo || *v > hi)
      throw InputError(where + " must hold integers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out.push_back(static_cast<I>(*v));
  }
  return out;
}

int integer(const toml::node_view<const toml::node>& n, const std::string& where, int lo, int hi, int fallback) {
  if (!n) return fallback;
  const auto v = n.value_exact<int64_t>();
  if (!v || *v < lo || *v > hi)
    throw InputError(where + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(*v);
}

// A family's own fastsim-train options and budget (a teacher's recipe needs more than PPO). The budget
// is a key of its own: an --iterations among the options would be overridden on --resume by the grid's.
void read_own_training(const toml::table& t, const std::string& where, std::vector<std::string>& options,
                       int& iterations) {
  options = strings(t["options"], where + ": options");
  iterations = integer(t["iterations"], where + ": iterations", 1, 100000, 0);
  for (const std::string& o : options)
    if (o == "--iterations" || o.rfind("--iterations=", 0) == 0)
      throw InputError(where + ": options: set the budget with 'iterations', not --iterations");
}

}  // namespace

Grid parse_grid(const std::string& text, const std::string& source) {
  toml::table parsed;
  try {
    parsed = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(msg.str());
  }
  const toml::table& t = parsed;
  only_keys(t, {"name", "maps", "seeds", "baselines", "train", "eval", "policies", "conservative"}, source);
  Grid g;
  g.source = source;
  g.name = t["name"].value_or(std::string());
  if (g.name.empty() || g.name.find('/') != std::string::npos || g.name[0] == '.')
    throw InputError(source + ": 'name' must be a non-empty string without '/' (it names the results directory)");
  g.maps = strings(t["maps"], source + ": maps");
  if (g.maps.empty()) throw InputError(source + ": 'maps' must list at least one map");
  g.seeds = integers<uint64_t>(t["seeds"], source + ": seeds", 0, INT64_MAX);
  g.baselines = strings(t["baselines"], source + ": baselines");
  for (const std::string& b : g.baselines)
    if (b != "nc" && b != "alinea") throw InputError(source + ": baselines: unknown '" + b + "' (nc or alinea)");
  if (const toml::table* tr = t["train"].as_table()) {
    only_keys(*tr, {"iterations", "options"}, source + ": [train]");
    g.train_iterations = integer((*tr)["iterations"], source + ": train.iterations", 1, 100000, g.train_iterations);
    g.train_options = strings((*tr)["options"], source + ": train.options");
    // The budget comes from 'iterations' in every command (new run and resume alike).
    for (const std::string& o : g.train_options)
      if (o == "--iterations" || o.rfind("--iterations=", 0) == 0)
        throw InputError(source + ": train.options: set the budget with 'iterations', not --iterations");
  }
  if (const toml::table* ev = t["eval"].as_table()) {
    only_keys(*ev, {"episodes", "options"}, source + ": [eval]");
    g.eval_episodes = integer((*ev)["episodes"], source + ": eval.episodes", 1, 20, g.eval_episodes);
    g.eval_options = strings((*ev)["options"], source + ": eval.options");
  }
  if (const toml::node* p = t.get("policies")) {
    const toml::array* arr = p->as_array();
    if (!arr) throw InputError(source + ": 'policies' must be an array of tables ([[policies]])");
    for (size_t k = 0; k < arr->size(); ++k) {
      const std::string where = source + ": policies[" + std::to_string(k) + "]";
      const toml::table* pt = (*arr)[k].as_table();
      if (!pt) throw InputError(where + " must be a table");
      only_keys(*pt, {"name", "variant", "av_percent", "obs_range", "options", "maps", "iterations"}, where);
      PolicyFamily f;
      f.name = (*pt)["name"].value_or(std::string());
      // A directory name and a column label: letters, digits, '.', '_' and '-' only.
      if (!(*pt)["name"].is_string() && pt->contains("name")) throw InputError(where + ": name must be a string");
      if (pt->contains("name") &&
          (f.name.empty() || f.name.size() > 40 || f.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") != std::string::npos))
        throw InputError(where + ": name must be 1-40 letters, digits, '.', '_' or '-', got '" + f.name + "'");
      for (const PolicyFamily& other : g.policies)
        if (!f.name.empty() && other.name == f.name)
          throw InputError(where + ": name '" + f.name + "' is used by another family");
      f.variant = (*pt)["variant"].value_or(std::string());
      if (f.variant != "dvc" && f.variant != "cvc" && f.variant != "cvtsc")
        throw InputError(where + ": variant must be \"dvc\", \"cvc\" or \"cvtsc\"");
      read_own_training(*pt, where, f.train_options, f.iterations);
      f.maps = strings((*pt)["maps"], where + ": maps");
      for (const std::string& m : f.maps)
        if (std::find(g.maps.begin(), g.maps.end(), m) == g.maps.end())
          throw InputError(where + ": map '" + m + "' is not one of the grid's maps");
      f.av_percent = integers<int>((*pt)["av_percent"], where + ": av_percent", 1, 100);
      f.obs_range_m = integers<int>((*pt)["obs_range"], where + ": obs_range", 1, 100000);
      if (f.av_percent.empty()) throw InputError(where + ": av_percent must list at least one share");
      if (f.obs_range_m.empty()) f.obs_range_m = {100};
      g.policies.push_back(f);
    }
  }
  if (const toml::node* c = t.get("conservative")) {
    const toml::table* ct = c->as_table();
    const std::string where = source + ": [conservative]";
    if (!ct) throw InputError(where + " must be a table");
    only_keys(*ct, {"map", "demand", "av_percent", "obs_range", "options", "iterations"}, where);
    ConservativeStudy& cs = g.conservative;
    cs.map = (*ct)["map"].value_or(std::string());
    if (cs.map.empty()) throw InputError(where + ": map must name a map");
    cs.demand_vph = (*ct)["demand"].value_or(0.0);
    if (!(cs.demand_vph >= 1 && cs.demand_vph <= kMaxDemandVph))
      throw InputError(where + ": demand must be a rate in veh/h in [1, " + std::to_string(static_cast<int>(kMaxDemandVph)) +
                       "]");
    cs.av_percent = integers<int>((*ct)["av_percent"], where + ": av_percent", 0, 100);
    if (cs.av_percent.empty()) throw InputError(where + ": av_percent must list at least one share");
    cs.obs_range_m = integer((*ct)["obs_range"], where + ": obs_range", 1, 100000, cs.obs_range_m);
    read_own_training(*ct, where, cs.train_options, cs.iterations);
    // The study sets the rate itself; a second --demand would make fastsim-eval refuse the command.
    for (const std::string& o : g.eval_options)
      if (o == "--demand") throw InputError(source + ": eval.options: --demand conflicts with [conservative] demand");
  }
  const bool needs_seeds =
      !g.policies.empty() ||
      std::any_of(g.conservative.av_percent.begin(), g.conservative.av_percent.end(), [](int p) { return p > 0; });
  if (needs_seeds && g.seeds.empty()) throw InputError(source + ": policies need 'seeds'");
  if (g.policies.empty() && g.baselines.empty()) throw InputError(source + ": neither policies nor baselines");
  return g;
}

Grid read_grid(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the grid file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_grid(ss.str(), path);
}

std::string Job::label() const {
  if (conservative)
    return kind == JobKind::Baseline ? "NC-cons" + std::to_string(av_percent)
                                     : "DVC-cons" + std::to_string(av_percent) + "-" + std::to_string(obs_range_m);
  if (kind == JobKind::Baseline) return controller == "nc" ? "NC" : "ALINEA";
  std::string v = variant == "dvc" ? "DVC" : variant == "cvc" ? "CVC" : "CVTSC";
  // The paper names CVC by its share only: it sees everything, so the range does not apply.
  const std::string name = variant == "dvc" ? v + "-" + std::to_string(av_percent) + "-" + std::to_string(obs_range_m)
                                            : v + "-" + std::to_string(av_percent);
  return family.empty() ? name : name + "-" + family;
}

namespace {
std::vector<std::string> new_train_args(const Grid& g, const Job& job);
std::vector<std::string> eval_args(const Grid& g, const Job& job);
}  // namespace

std::vector<Job> expand(const Grid& g, const std::string& results_dir, const std::string& maps_dir) {
  std::vector<Job> jobs;
  std::set<std::string> ids;
  auto add = [&](Job j) {
    j.id = j.map + (j.conservative ? "/conservative/" : "/") + j.label() +
           (j.kind == JobKind::Policy ? "/s" + std::to_string(j.seed) : "");
    if (!ids.insert(j.id).second) return;  // the same policy listed twice in the file
    // The identity names the job's own directory as JOB: the same results under another spelling of
    // --results (./r, an absolute path) are still this job's.
    j.dir = "JOB";
    j.train_identity = j.kind == JobKind::Policy ? shell_line(new_train_args(g, j)) : std::string();
    j.eval_identity = shell_line(eval_args(g, j));
    j.dir = results_dir + "/" + j.id;
    jobs.push_back(j);
  };
  for (const std::string& m : g.maps) {
    Map map;
    try {
      map = load_map(m, maps_dir);  // unknown maps fail here, naming the map
    } catch (const InputError& e) {
      throw InputError(g.source + ": maps: " + e.what());
    }
    for (const std::string& b : g.baselines) {
      if (b == "alinea" && map.scenario.meter.traffic_light < 0) continue;
      Job j;
      j.map = m;
      j.controller = b;
      add(j);
    }
  }
  for (const std::string& m : g.maps)
    for (const PolicyFamily& f : g.policies)
      for (int share : f.av_percent) {
        if (!f.maps.empty() && std::find(f.maps.begin(), f.maps.end(), m) == f.maps.end()) continue;
        for (int range : f.obs_range_m) {
          if (f.variant != "dvc" && range != f.obs_range_m.front()) continue;  // CVC and CVTSC have no range
          for (uint64_t seed : g.seeds) {
            Job j;
            j.kind = JobKind::Policy;
            j.map = m;
            j.controller = "policy";
            j.variant = f.variant;
            j.family = f.name;
            j.train_options = f.train_options;
            j.iterations = f.iterations;
            j.av_percent = share;
            j.obs_range_m = range;
            j.seed = seed;
            add(j);
          }
        }
      }
  const ConservativeStudy& cs = g.conservative;
  if (!cs.map.empty()) {
    try {
      load_map(cs.map, maps_dir);
    } catch (const InputError& e) {
      throw InputError(g.source + ": [conservative] map: " + e.what());
    }
    for (int share : cs.av_percent) {
      Job j;
      j.map = cs.map;
      j.controller = "nc";
      j.conservative = true;
      j.demand_vph = cs.demand_vph;
      j.av_percent = share;
      j.obs_range_m = cs.obs_range_m;
      add(j);
      if (share == 0) continue;  // no AVs: nothing to control
      for (uint64_t seed : g.seeds) {
        Job p = j;
        p.kind = JobKind::Policy;
        p.controller = "policy";
        p.variant = "dvc";
        p.seed = seed;
        p.train_options = cs.train_options;
        p.iterations = cs.iterations;
        add(p);
      }
    }
  }
  return jobs;
}

namespace {
std::string share_text(int percent) {
  std::ostringstream s;
  s << percent / 100.0;
  return s.str();
}
}  // namespace

namespace {

// fastsim-train's options of a new run of the job (after the program's path; without --threads and
// --maps-dir, which do not change its results).
std::vector<std::string> new_train_args(const Grid& g, const Job& job) {
  const std::string iterations = std::to_string(job.iterations > 0 ? job.iterations : g.train_iterations);
  std::vector<std::string> cmd = {"--map",        job.map,
                                  job.variant == "cvtsc" ? "--controller" : "--variant",
                                  job.variant,    "--av-share",
                                  share_text(job.av_percent),
                                  "--obs-range",  std::to_string(job.obs_range_m),
                                  "--seed",       std::to_string(job.seed),
                                  "--iterations", iterations,
                                  "--out",        job.run_dir(),
                                  "--overwrite"};
  if (job.conservative) cmd.push_back("--conservative-avs");
  cmd.insert(cmd.end(), g.train_options.begin(), g.train_options.end());
  cmd.insert(cmd.end(), job.train_options.begin(), job.train_options.end());
  return cmd;
}

// fastsim-eval's options of the job, without --threads, --json-out and --maps-dir.
std::vector<std::string> eval_args(const Grid& g, const Job& job) {
  std::vector<std::string> cmd;
  if (job.kind == JobKind::Policy)
    cmd.insert(cmd.end(), {"--checkpoint", job.run_dir() + "/policy.bin"});
  else
    cmd.insert(cmd.end(), {"--map", job.map, "--controller", job.controller});
  if (job.conservative) {
    std::ostringstream d;
    d << job.demand_vph;
    cmd.insert(cmd.end(), {"--demand", d.str()});
    // The policy keeps the AV share and type it trained with; no control needs them given.
    if (job.kind == JobKind::Baseline)
      cmd.insert(cmd.end(), {"--av-share", share_text(job.av_percent), "--conservative-avs", "yes"});
  }
  cmd.insert(cmd.end(), {"--episodes", std::to_string(g.eval_episodes)});
  cmd.insert(cmd.end(), g.eval_options.begin(), g.eval_options.end());
  return cmd;
}

}  // namespace

std::vector<std::string> train_command(const Grid& g, const Job& job, const std::string& bin_dir, int threads,
                                       const std::string& maps_dir) {
  if (job.kind != JobKind::Policy) return {};
  const std::string train = bin_dir + "/fastsim-train";
  std::vector<std::string> cmd;
  if (std::ifstream(job.run_dir() + "/checkpoint.bin")) {
    cmd = {train, "--resume", job.run_dir(), "--iterations",
           std::to_string(job.iterations > 0 ? job.iterations : g.train_iterations)};
  } else {
    // A run directory without a checkpoint holds at most a run.json of a job killed before its first
    // checkpoint: it starts again.
    cmd = {train};
    const std::vector<std::string> args = new_train_args(g, job);
    cmd.insert(cmd.end(), args.begin(), args.end());
  }
  cmd.insert(cmd.end(), {"--threads", std::to_string(threads)});
  if (!maps_dir.empty()) cmd.insert(cmd.end(), {"--maps-dir", maps_dir});
  return cmd;
}

std::vector<std::string> eval_command(const Grid& g, const Job& job, const std::string& bin_dir, int threads,
                                      const std::string& maps_dir) {
  std::vector<std::string> cmd = {bin_dir + "/fastsim-eval"};
  const std::vector<std::string> args = eval_args(g, job);
  cmd.insert(cmd.end(), args.begin(), args.end());
  cmd.insert(cmd.end(), {"--threads", std::to_string(threads), "--json-out", job.eval_json()});
  if (!maps_dir.empty()) cmd.insert(cmd.end(), {"--maps-dir", maps_dir});
  return cmd;
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                                          "-_./=:,+@%") == std::string::npos;
    if (plain) {
      line += a;
    } else {
      line += '\'';
      for (char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
      line += '\'';
    }
  }
  return line;
}

}  // namespace fastsim::harness
