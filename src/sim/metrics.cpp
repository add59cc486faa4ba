#include "swan/sim/metrics.hpp"

#include <cmath>

namespace swan {

void RunningStats::Add(double x) {
  max_abs = std::max(max_abs, std::abs(x));
  sum += x;
  sum_sq += x * x;
  ++count;
}

double RunningStats::rms() const { return count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0; }
double RunningStats::mean() const { return count > 0 ? sum / static_cast<double>(count) : 0.0; }

}  // namespace swan
