#pragma once
// One number a settings loader accepts: its key path and the documented range the loader
// enforces. A JsonReader given a log collects them, so tools (the car-file parameter sweep) read
// the ranges from the loader itself instead of keeping a second copy.
#include <string>
#include <vector>

namespace esplab {

struct NumberRange {
  std::string key_path;  // e.g. "front.spring_rate_npm"
  double min = 0;
  double max = 0;
};
using NumberRangeLog = std::vector<NumberRange>;

}  // namespace esplab
