// CLI11 validators for numeric flags: the value must be a decimal number (ParseDouble /
// ParseInt of util/parse_number.h: no hexadecimal, no sign on an unsigned count, nothing
// trailing) inside the range, so that a bad flag is refused naming the flag as the user
// wrote it, before any library Options::Check() sees it.
#pragma once

#include <cstdint>
#include <limits>

#include <CLI/CLI.hpp>

namespace drogue {

// An integer in [min, max].
CLI::Validator IntegerIn(long long min, long long max);
// A finite number in [min, max].
CLI::Validator NumberIn(double min, double max);

// Seeds: any non-negative 64-bit signed integer.
inline CLI::Validator SeedFlag() { return IntegerIn(0, std::numeric_limits<std::int64_t>::max()); }

}  // namespace drogue
