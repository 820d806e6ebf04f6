// fastsim-experiments: the paper's experiment grid (SPEC §8) from a file: its jobs listed, run K at a
// time or one by index (for a cluster scheduler), skipped when done and continued when interrupted;
// and the report (Table I, Table II, learning curves) from the results.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "examples/cli_common.hpp"
#include "harness/grid.hpp"
#include "harness/job_state.hpp"
#include "harness/report.hpp"
#include "harness/runner.hpp"
#include "sim/net/scenario.hpp"

#ifndef FASTSIM_SOURCE_DIR
#define FASTSIM_SOURCE_DIR "."
#endif

using namespace fastsim;
using namespace fastsim::harness;

namespace {

// The directory of this executable: fastsim-train and fastsim-eval are built beside it.
std::string own_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string status_of(const Job& j) {
  std::error_code ec;
  if (job_done(j)) return "done";
  if (!job_options_match(j) && std::filesystem::exists(j.dir, ec)) return "changed";
  if (std::filesystem::exists(j.train_done(), ec)) return "trained";
  if (std::filesystem::exists(j.run_dir() + "/checkpoint.bin", ec)) return "started";
  return "todo";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The experiment grid of SPEC 8 from a TOML file (experiments/quick.toml, experiments/paper.toml): one job per\n"
      "policy (fastsim-train, then fastsim-eval of its policy) and per baseline (fastsim-eval of NC or ALINEA),\n"
      "each with its own directory under the results. `run` runs the jobs not done yet, --jobs at a time;\n"
      "an interrupted grid continues where it stopped (training resumes from its checkpoint). `run --list`\n"
      "prints the job list and `run --job I` runs one job, for a cluster scheduler (README: Slurm).\n"
      "`report` writes Table I (throughput), Table II (on_ramp T_wait) and the learning curves.",
      "fastsim-experiments"};
  app.require_subcommand(1);
  std::string grid_file, results, maps_dir_opt;
  int jobs = 1, threads = 0;
  std::string job_text;
  bool list = false, no_plots = false;
  CLI::App* run = app.add_subcommand("run", "Run the grid's jobs that are not done (or list them, or run one)");
  CLI::App* report = app.add_subcommand("report", "Tables and figures from the grid's results");
  for (CLI::App* sub : {run, report}) {
    sub->add_option("grid", grid_file, "Grid file (TOML)")->required();
    sub->add_option("--results", results, "Results directory (default: results/<the grid's name>)");
    sub->add_option("--maps-dir", maps_dir_opt, "Directory holding the maps");
  }
  run->add_option("--jobs", jobs, "Jobs at a time")->check(CLI::Range(1, 64))->capture_default_str();
  run->add_option("--threads", threads, "OpenMP threads per job (default: the cores divided by --jobs)")
      ->check(thread_count());
  run->add_option("--job", job_text, "Run only the job of this index (of --list), in the foreground")
      ->check(integer_within(0, 1000000000));
  run->add_flag("--list", list, "Print the job list (index, status, id, commands) and exit");
  report->add_flag("--no-plots", no_plots, "Tables only (no learning-curve figures, which need python3-matplotlib)");
  return run_cli(app, argc, argv, [&]() {
    const Grid g = read_grid(grid_file);
    if (results.empty()) results = "results/" + g.name;
    const std::string root = maps_dir(maps_dir_opt);
    const std::vector<Job> all = expand(g, results, root);
    if (report->parsed()) {
      std::vector<std::string> missing;
      for (const std::string& f : write_report(g, all, results, &missing)) std::printf("wrote %s\n", f.c_str());
      if (!missing.empty())
        std::printf("%zu of %zu jobs not done yet (first: %s); their cells are missing\n", missing.size(), all.size(),
                    missing.front().c_str());
      std::fflush(stdout);  // before the plot script's own output
      if (no_plots) return 0;
      const std::string cmd = "/usr/bin/python3 '" FASTSIM_SOURCE_DIR "/scripts/plot_experiments.py' '" + results +
                              "' '" + results + "'";
      if (std::system(cmd.c_str()) != 0)
        throw InputError("the learning-curve figures failed (" + cmd +
                         "); the tables are written; --no-plots skips the figures");
      return 0;
    }
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    RunOptions o;
    o.bin_dir = own_dir();
    o.maps_dir = maps_dir_opt;
    o.jobs = jobs;
    o.threads = threads > 0 ? threads : std::max(1, cores / jobs);
    if (list) {
      for (size_t i = 0; i < all.size(); ++i) {
        const Job& j = all[i];
        std::string line;
        if (j.kind == JobKind::Policy) line = shell_line(train_command(g, j, o.bin_dir, o.threads, o.maps_dir)) + " && ";
        line += shell_line(eval_command(g, j, o.bin_dir, o.threads, o.maps_dir));
        std::printf("%zu\t%s\t%s\t%s\n", i, status_of(j).c_str(), j.id.c_str(), line.c_str());
      }
      return 0;
    }
    if (run->count("--job") > 0) {
      const int job_index = std::stoi(job_text);
      if (job_index >= static_cast<int>(all.size()))
        throw InputError("--job " + std::to_string(job_index) + ": the grid has jobs 0 to " +
                         std::to_string(all.size() - 1) + " (see --list)");
      const Job& j = all[job_index];
      switch (run_job(g, j, o)) {
        case JobOutcome::Done: std::printf("job %d %s done\n", job_index, j.id.c_str()); return 0;
        case JobOutcome::AlreadyDone: std::printf("job %d %s was done already\n", job_index, j.id.c_str()); return 0;
        case JobOutcome::Interrupted:
          std::printf("job %d %s interrupted; run it again to continue\n", job_index, j.id.c_str());
          return 1;
        case JobOutcome::Failed: throw InputError("job " + std::to_string(job_index) + " " + j.id + " failed, see " + j.log_file());
      }
    }
    return run_grid(g, all, o) == 0 ? 0 : 1;
  });
}
