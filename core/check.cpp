#include "core/check.hpp"

namespace cl::detail {

void checkFailed(const char* file, int line, const std::string& what) {
  throw InternalError(std::string(file) + ":" + std::to_string(line) + ": " + what);
}

}  // namespace cl::detail
