#pragma once
#include <string>
#include <vector>

namespace mcrt {

// `mcrt-render canonical JOB.json|-`: prints the job with every default filled in, keys sorted,
// on one line. Two jobs that render the same image print the same line, and rendering it gives
// the same `job_hash` as rendering the job as written.
// A JSON array of jobs (one process for a whole study) prints an array in the same order, with
// null for each invalid job; its error goes to stderr as "[i].key: message" and the exit code
// is 2. A single invalid job exits 2 with the result line `render` would print.
int canonical_command(const std::vector<std::string>& args);

}  // namespace mcrt
