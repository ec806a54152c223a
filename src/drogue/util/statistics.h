// Order statistics of samples, as every summary of the project reports them.
#pragma once

#include <vector>

namespace drogue {

// The p-th percentile (p in [0, 100]) by linear interpolation between order statistics, as
// numpy's default. Throws InputError for no values or p outside [0, 100].
double Percentile(std::vector<double> values, double p);

}  // namespace drogue
