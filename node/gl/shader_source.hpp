#pragma once
// GLSL sources from shaders/ (embedded at build time), with `#include "file"` resolved against the
// shaders/ root, `#define`s for variants, and `#line` directives so that compiler messages can be
// mapped back to file and line.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cl::gl {

using Defines = std::vector<std::pair<std::string, std::string>>;

struct ShaderSource {
  std::string text;                // ready for glShaderSource
  std::vector<std::string> files;  // source-string number → file, as used in #line
};

// Throws InternalError for a missing file, an include cycle, or a missing #version line.
[[nodiscard]] ShaderSource loadShader(std::string_view path, const Defines& defines = {});

// Rewrites a compiler log's "0:12(5):" (Mesa) and "0(12) :" (NVIDIA) locations as
// "shaders/file:12:".
[[nodiscard]] std::string annotateShaderLog(std::string_view log,
                                            const std::vector<std::string>& files);

}  // namespace cl::gl
