#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

#include "util/printable.h"

namespace mcrt {

// Bad input, named by where it is. `where` is a JSON key path such as
// "integrator.roulette.p", a file path, or "--count" for a command-line flag;
// `expected` says what would have been accepted. Commands map it to exit code 2.
// Both parts may quote input, so both are cut to a printable prefix: the message stays one
// short line whatever the input (call sites quote at most kQuotedPrefixBytes of a value).
class InputError : public std::runtime_error {
 public:
  static constexpr size_t kMaxWhereBytes = 4200;  // a path up to PATH_MAX survives whole
  static constexpr size_t kMaxExpectedBytes = 1000;

  InputError(const std::string& where, const std::string& expected)
      : InputError(printable_prefix(where, kMaxWhereBytes), printable_prefix(expected, kMaxExpectedBytes), 0) {}
  const std::string& where() const { return where_; }

 private:
  InputError(std::string where, const std::string& expected, int)
      : std::runtime_error(where + ": " + expected), where_(std::move(where)) {}
  std::string where_;
};

}  // namespace mcrt
