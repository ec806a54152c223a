#include "drogue/util/parse_number.h"

#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "drogue/util/error.h"

namespace drogue {
namespace {

std::string RangeText(double min, double max) {
  std::ostringstream text;
  text << std::setprecision(12) << "[" << min << ", " << max << "]";
  return text.str();
}

// from_chars takes no '+'; one is allowed before a digit or a point.
std::string_view WithoutPlus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}

}  // namespace

double ParseDouble(std::string_view text, const std::string& what, double min, double max) {
  double value = 0;
  const std::string_view digits = WithoutPlus(text);
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  CheckInput(error != std::errc::invalid_argument && end == digits.data() + digits.size(),
             what + ": '" + std::string(text) + "' is not a number");
  CheckInput(error != std::errc::result_out_of_range && std::isfinite(value),
             what + ": '" + std::string(text) + "' is not a finite number");
  CheckInput(value >= min && value <= max,
             what + ": " + std::string(text) + " is outside " + RangeText(min, max));
  return value;
}

long long ParseInt(std::string_view text, long long min, long long max, const std::string& what) {
  long long value = 0;
  const std::string_view digits = WithoutPlus(text);
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  CheckInput(error != std::errc::invalid_argument && end == digits.data() + digits.size(),
             what + ": '" + std::string(text) + "' is not an integer");
  CheckInput(error != std::errc::result_out_of_range && value >= min && value <= max,
             what + ": " + std::string(text) + " is outside [" + std::to_string(min) + ", " +
                 std::to_string(max) + "]");
  return value;
}

}  // namespace drogue
