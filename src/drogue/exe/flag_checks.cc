#include "drogue/exe/flag_checks.h"

#include <iomanip>
#include <sstream>
#include <string>

#include "drogue/util/error.h"
#include "drogue/util/parse_number.h"

namespace drogue {

CLI::Validator IntegerIn(long long min, long long max) {
  const std::string expected =
      "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, expected](std::string& text) -> std::string {
        try {
          ParseInt(text, min, max, "");
        } catch (const InputError&) {
          return expected + ", got '" + text + "'";
        }
        return "";
      },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

CLI::Validator NumberIn(double min, double max) {
  std::ostringstream range;
  range << std::setprecision(12) << "[" << min << ", " << max << "]";
  return CLI::Validator(
      [min, max, range = range.str()](std::string& text) -> std::string {
        try {
          ParseDouble(text, "", min, max);
        } catch (const InputError&) {
          return "expected a number in " + range + ", got '" + text + "'";
        }
        return "";
      },
      "NUMBER in " + range.str());
}

}  // namespace drogue
