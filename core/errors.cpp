#include "core/errors.hpp"

#include <sstream>

namespace cl {

InputError InputError::at(std::string_view file, int line, int column, std::string_view key,
                          std::string_view message) {
  std::ostringstream text;
  text << file;
  if (line > 0) {
    text << ':' << line;
    if (column > 0) text << ':' << column;
  }
  if (!file.empty()) text << ": ";
  if (!key.empty()) text << key << ": ";
  text << message;
  return InputError(text.str());
}

}  // namespace cl
