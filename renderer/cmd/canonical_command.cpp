#include "cmd/canonical_command.h"

#include <iostream>

#include "cmd/result_line.h"
#include "render/job.h"

namespace mcrt {

int canonical_command(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::cerr << "usage: mcrt-render canonical JOB.json|-   (a job or a JSON array of jobs)\n";
    return 2;
  }
  return run_reporting_errors([&] {
    const nlohmann::json input = read_job_json(args[0]);
    if (!input.is_array()) {
      std::cout << parse_job(input).canonical.dump() << std::endl;
      return 0;
    }
    nlohmann::json canonical = nlohmann::json::array();
    int invalid = 0;
    for (size_t i = 0; i < input.size(); ++i) {
      try {
        canonical.push_back(parse_job(input[i]).canonical);
      } catch (const InputError& error) {
        std::cerr << "mcrt-render: [" << i << "]." << error.what() << "\n";
        canonical.push_back(nullptr);
        ++invalid;
      }
    }
    std::cout << canonical.dump() << std::endl;
    return invalid ? 2 : 0;
  });
}

}  // namespace mcrt
