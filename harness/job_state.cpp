// Job directories: the options they hold results of, and whether those results are complete.
#include "harness/job_state.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"

namespace fastsim::harness {
namespace fs = std::filesystem;

namespace {

std::string job_json(const Job& job) { return job.dir + "/job.json"; }

struct Recorded {
  bool ok = false;
  std::string train, eval;
};

// The identities recorded in job.json (ok false if none can be read).
Recorded recorded(const Job& job) {
  std::ifstream in(job_json(job));
  if (!in) return {};
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return {true, j.at("train").get<std::string>(), j.at("eval").get<std::string>()};
  } catch (const nlohmann::json::exception&) {
    return {};
  }
}

// Moves `names` of the job's directory (all but the lock and earlier superseded results if empty)
// into a new DIR/superseded-K/.
void set_aside(const Job& job, const std::vector<std::string>& names) {
  std::error_code ec;
  std::vector<fs::path> entries;
  if (names.empty()) {
    for (const auto& e : fs::directory_iterator(job.dir, ec)) {
      const std::string name = e.path().filename().string();
      if (name != "lock" && name.rfind("superseded-", 0) != 0) entries.push_back(e.path());
    }
  } else {
    for (const std::string& n : names)
      if (fs::exists(job.dir + "/" + n, ec)) entries.push_back(job.dir + "/" + n);
  }
  if (entries.empty()) return;
  int k = 1;
  while (fs::exists(job.dir + "/superseded-" + std::to_string(k), ec)) ++k;
  const std::string aside = job.dir + "/superseded-" + std::to_string(k);
  fs::create_directories(aside, ec);
  if (ec) throw InputError(aside + ": cannot create: " + ec.message());
  for (const fs::path& p : entries) {
    fs::rename(p, aside / p.filename(), ec);
    if (ec) throw InputError(p.string() + ": cannot move aside into " + aside + ": " + ec.message());
  }
}

}  // namespace

std::string eval_json_problem(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "missing";
  nlohmann::json rows;
  try {
    rows = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return "not JSON (truncated?)";
  }
  if (!rows.is_array() || rows.empty()) return "not a non-empty array of evaluated rates";
  for (const auto& r : rows) {
    if (!r.is_object()) return "a row is not an object";
    for (const char* key : {"demand_vph", "throughput_pct", "t_wait_s", "travel_time_median_s"}) {
      const auto it = r.find(key);
      if (it == r.end() || !it->is_number() || !std::isfinite(it->get<double>()))
        return std::string("a row has no number '") + key + "'";
    }
  }
  return {};
}

bool job_options_match(const Job& job) {
  const Recorded r = recorded(job);
  return r.ok && r.train == job.train_identity && r.eval == job.eval_identity;
}

bool job_done(const Job& job) { return job_options_match(job) && eval_json_problem(job.eval_json()).empty(); }

void prepare_job_dir(const Job& job) {
  std::error_code ec;
  const Recorded r = recorded(job);
  if (!r.ok || r.train != job.train_identity) {
    set_aside(job, {});  // another training (or none recorded): nothing here is this job's
  } else if (r.eval != job.eval_identity) {
    set_aside(job, {"eval.json"});  // the training stands, its evaluation is redone
  } else if (fs::exists(job.eval_json(), ec) && !eval_json_problem(job.eval_json()).empty()) {
    fs::remove(job.eval_json(), ec);  // a damaged evaluation is redone
  }
  if (!r.ok || r.train != job.train_identity || r.eval != job.eval_identity) {
    AtomicFile f(job_json(job));
    f.stream() << nlohmann::json{{"id", job.id}, {"train", job.train_identity}, {"eval", job.eval_identity}}.dump(2)
               << "\n";
    f.commit();
  }
}

}  // namespace fastsim::harness
