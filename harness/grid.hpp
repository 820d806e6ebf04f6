// The experiment grid of SPEC §8 as a file (TOML), and its expansion into jobs: one per policy (its
// training, then its evaluation) and one per baseline evaluation. Every job is an ordinary
// fastsim-train / fastsim-eval command line with its own output directory, so any scheduler can run it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace fastsim::harness {

// Policies of one actor variant over AV shares and observation ranges (crossed with maps and seeds).
// "cvtsc" is SPEC 8's ITSC at the intersections: a centralised policy of virtual signals
// (fastsim-train --controller cvtsc), named by its AV share like CVC.
struct PolicyFamily {
  std::string name;              // optional: tells apart families of one variant and share (DVC-20-100-<name>)
  std::string variant;           // "dvc", "cvc" or "cvtsc"
  std::vector<int> av_percent;   // e.g. {5, 10, 20, 40, 80}
  std::vector<int> obs_range_m;  // e.g. {100, 50}
  std::vector<std::string> train_options;  // after the grid's [train] options (a repeated option: this one)
  std::vector<std::string> maps;           // of the grid's maps, the ones it runs on (empty: all)
  int iterations = 0;                      // training iterations (0: the grid's [train] iterations)
};

// SPEC 8's conservative-AV study: AVs of the conservative type at each share, no control against a DVC
// policy trained with them, on one map at one input rate (the paper: on_ramp, 3500 veh/h, 0-80 %).
struct ConservativeStudy {
  std::string map;                // "" = no study
  double demand_vph = 0.0;
  std::vector<int> av_percent;    // 0 = no AVs at all (NC only)
  int obs_range_m = 100;
  std::vector<std::string> train_options;  // its DVC's own fastsim-train options, after [train]'s
  int iterations = 0;                      // its DVC's training iterations (0: the grid's)
};

struct Grid {
  std::string name;    // the results directory's default name
  std::string source;  // the file, for messages
  std::vector<std::string> maps;
  std::vector<uint64_t> seeds;
  std::vector<std::string> baselines;  // "nc", "alinea" (ALINEA only on maps with a meter)
  std::vector<PolicyFamily> policies;
  int train_iterations = 40;
  std::vector<std::string> train_options;  // extra fastsim-train options, e.g. {"--epochs", "2"}
  int eval_episodes = 20;
  std::vector<std::string> eval_options;   // extra fastsim-eval options (both policies and baselines)
  ConservativeStudy conservative;
};

// Throws InputError naming the file and the problem (unknown keys are errors, not ignored).
Grid read_grid(const std::string& path);
Grid parse_grid(const std::string& text, const std::string& source);

enum class JobKind { Policy, Baseline };

struct Job {
  JobKind kind = JobKind::Baseline;
  std::string map;
  std::string controller;  // "policy", "nc", "alinea"
  std::string variant;     // policies: "dvc" / "cvc" / "cvtsc"
  std::string family;      // the family's name ("" if it has none)
  std::vector<std::string> train_options;  // the family's own fastsim-train options
  int iterations = 0;                      // the family's training iterations (0: the grid's)
  int av_percent = 0, obs_range_m = 0;
  uint64_t seed = 0;
  bool conservative = false;  // a job of the conservative-AV study (its AVs conservative, one rate)
  double demand_vph = 0.0;    // the study's rate (0: every rate of the map)
  std::string id;   // "lane_drop/DVC-20-100/s8715736", "lane_drop/NC"; also its directory under the results
  std::string dir;  // results directory / id
  // Every option of its commands that shapes its results (not threads or the maps directory), its
  // identity beyond the id: results of other options are not this job's. The training's (a policy's
  // new-run command; "" for a baseline) and the evaluation's, so that a changed evaluation does not
  // throw away a training it can still use.
  std::string train_identity, eval_identity;
  // The policy's name as the paper writes it (DVC-20-100, CVC-20), or NC / ALINEA; in the
  // conservative study NC-cons20 and DVC-cons20-100.
  std::string label() const;
  std::string run_dir() const { return dir + "/run"; }       // fastsim-train's --out
  std::string eval_json() const { return dir + "/eval.json"; }  // written last: the job is done
  std::string train_done() const { return dir + "/train.done"; }
  std::string log_file() const { return dir + "/log.txt"; }
};

// Baselines first (per map), then the policies: map x family x AV share x range x seed, in the
// file's order; then the conservative-AV study (NC and DVC per share, under <map>/conservative/). Every map is loaded from maps_dir (an unknown map is an error now, not in job 37);
// ALINEA runs only on maps with a meter.
std::vector<Job> expand(const Grid& g, const std::string& results_dir, const std::string& maps_dir);

// The command lines of a job as argv; bin_dir holds fastsim-train and fastsim-eval. A policy job
// trains first (train_command; empty for a baseline): a new run, or --resume of the run in its
// directory (an interrupted job continues from its checkpoint); the runner skips it once train.done
// exists. threads: OpenMP threads per command.
std::vector<std::string> train_command(const Grid& g, const Job& job, const std::string& bin_dir, int threads,
                                       const std::string& maps_dir);
std::vector<std::string> eval_command(const Grid& g, const Job& job, const std::string& bin_dir, int threads,
                                      const std::string& maps_dir);

// A command as one shell-quoted line (for --list and the logs).
std::string shell_line(const std::vector<std::string>& argv);

}  // namespace fastsim::harness
