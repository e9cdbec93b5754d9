// mcrt-render: the worker. Parses the command line and hands it to one command; the commands
// parse, validate and wire the libraries together.
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "cmd/bench_command.h"
#include "cmd/canonical_command.h"
#include "cmd/compare_command.h"
#include "cmd/render_command.h"
#include "cmd/sampling_commands.h"
#include "mcrt_version.h"

namespace {

// A plain function pointer, so an overloaded command resolves to its (args) form.
using Command = int (*)(const std::vector<std::string>&);

const std::map<std::string, std::pair<Command, const char*>>& commands() {
  static const std::map<std::string, std::pair<Command, const char*>> table = {
      {"render", {mcrt::render_command, "render JOB.json|-      render one job (the default command)"}},
      {"canonical", {mcrt::canonical_command, "canonical JOB.json|-   the job with every default filled in (or an array of jobs)"}},
      {"compare", {mcrt::compare_command, "compare A.exr REF.exr  RMSE, relative MSE and MAE of A against REF"}},
      {"samples", {mcrt::samples_command, "samples --sampler S ...  print a sampler's points as CSV"}},
      {"discrepancy", {mcrt::discrepancy_command, "discrepancy --sampler S ...  star and L2-star discrepancy"}},
      {"integrate", {mcrt::integrate_command, "integrate --integrand F --sampler S ...  MSE on analytic integrals"}},
      {"sampler-bench", {mcrt::sampler_bench_command, "sampler-bench          samples/s per sampler"}},
      {"bench", {mcrt::bench_command, "bench [--quick]        paths/s and rays/s against bare Embree"}},
  };
  return table;
}

void print_usage(std::ostream& out) {
  out << "usage: mcrt-render COMMAND [ARGS]   (mcrt-render JOB.json renders)\n";
  for (const auto& [name, entry] : commands()) out << "  " << entry.second << "\n";
  out << "  --version\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    print_usage(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << mcrt::kRendererVersion << "\n";
    return 0;
  }
  const auto found = commands().find(args[0]);
  if (found == commands().end()) {
    if (args[0].starts_with("-") && args[0] != "-") {
      std::cerr << "mcrt-render: unknown option " << args[0] << "\n";
      print_usage(std::cerr);
      return 2;
    }
    return mcrt::render_command(args);  // a job file: render is the default command
  }
  return found->second.first(std::vector<std::string>(args.begin() + 1, args.end()));
}
