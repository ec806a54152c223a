#include "drogue/util/statistics.h"

#include <algorithm>
#include <cmath>

#include "drogue/util/error.h"

namespace drogue {

double Percentile(std::vector<double> values, double p) {
  CheckInput(!values.empty(), "Percentile: no values");
  CheckInput(p >= 0 && p <= 100, "Percentile: p must be in [0,100]");
  std::sort(values.begin(), values.end());
  const double position = p / 100 * (values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - below) * (values[above] - values[below]);
}

}  // namespace drogue
