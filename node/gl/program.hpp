#pragma once
// A linked GLSL program built from embedded shader files.
#include <string_view>

#include "core/region.hpp"
#include "node/gl/objects.hpp"
#include "node/gl/shader_source.hpp"

namespace cl::gl {

class Program {
 public:
  // Vertex + fragment program; `fragment` may be empty for depth-only passes.
  [[nodiscard]] static Program graphics(std::string_view vertex, std::string_view fragment,
                                        const Defines& defines = {});
  [[nodiscard]] static Program compute(std::string_view source, const Defines& defines = {});

  [[nodiscard]] GLuint id() const { return name_.id(); }
  void use() const { glUseProgram(name_.id()); }
  // Compute programs with 8×8 work groups: use, set `glRegion` (origin, size, in GL's texel
  // coordinates: rows from the bottom) at uniform location 0, dispatch over it, and make its image
  // writes visible to the fetches and copies that follow.
  void dispatchOver(const Region& glRegion) const;

 private:
  ProgramName name_;
};

}  // namespace cl::gl
