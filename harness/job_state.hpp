// What a job's directory says about it: whose results it holds (job.json: the job's full options)
// and whether they are complete (eval.json, checked). A job is done only when both hold, so that a
// job whose options changed is run again and a damaged evaluation is redone, never reported.
#pragma once
#include <string>

#include "harness/grid.hpp"

namespace fastsim::harness {

// "" if path holds an evaluation as fastsim-eval --json-out writes it (a non-empty array of rates,
// each with its figures as finite numbers); otherwise what is wrong with it.
std::string eval_json_problem(const std::string& path);

// The job's directory holds results of these very options.
bool job_options_match(const Job& job);

// Done: its options match and its eval.json is whole.
bool job_done(const Job& job);

// Before a job runs: results of other options (or of none recorded) are moved into
// DIR/superseded-K/ (kept, never read by the report): everything for another training, eval.json
// for another evaluation of the same training; a damaged eval.json is removed; job.json records the
// options. The caller holds the job's lock.
void prepare_job_dir(const Job& job);

}  // namespace fastsim::harness
