// libFuzzer harness for the job parser: any bytes must parse into a job or be refused with
// InputError (or a JSON parse error), never crash, leak or hit undefined behaviour (built with
// ASan/UBSan, see CMakeLists.txt). Run from the repository root so scene paths resolve.
// The nesting limit comes first, as in `mcrt-render render`.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "render/job.h"
#include "util/input_error.h"
#include "util/json_depth.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    mcrt::require_nesting_at_most(std::string_view(reinterpret_cast<const char*>(data), size), mcrt::kMaxJobNesting,
                                  "job");
    const nlohmann::json job = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
    if (job.is_discarded()) return 0;
    mcrt::parse_job(job);
  } catch (const mcrt::InputError& error) {
    // Every refusal names where the problem is.
    if (error.where().empty()) __builtin_trap();
  }
  return 0;
}
