// Errors of the drogue library.
//
// Bad input (a file that cannot be read, a missing key, an option out of range) throws
// InputError, whose message names the file or field and the problem. Anything else that
// throws is an internal error. The library never exits and never prints to stdout; only
// the `drogue` executable's main turns these into exit codes: 2 for InputError, 1 otherwise.
// Expected failures of a stage (too few matches, target lost) are not errors: they come
// back as `success = false` in the stage's Result.
#pragma once

#include <stdexcept>
#include <string>

namespace drogue {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError(message) unless `condition` holds. Used by every Options::Check().
inline void CheckInput(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

}  // namespace drogue
