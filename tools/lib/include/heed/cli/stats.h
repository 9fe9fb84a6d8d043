#pragma once
// Small statistics for the timing reports of `heed track` and `heed run`.

#include <algorithm>
#include <vector>

namespace heed::cli {

/// The upper median (element n/2 in sorted order) of the values; 0 for none.
inline double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace heed::cli
