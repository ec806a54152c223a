// Strict parsing of numbers read from files and flags.
//
// The whole text must be one decimal number (std::from_chars after an optional '+': no
// blanks, no hexadecimal, no trailing characters), finite and inside the given range; otherwise
// InputError names `what` (the file and key, or the flag, as the user wrote it) and the text.
#pragma once

#include <string>
#include <string_view>

namespace drogue {

// A finite double in [min, max].
double ParseDouble(std::string_view text, const std::string& what, double min = -1e300,
                   double max = 1e300);

// An integer in [min, max] (written without a fraction or an exponent).
long long ParseInt(std::string_view text, long long min, long long max, const std::string& what);

}  // namespace drogue
