#include "node/gl/loop_budget.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <string>

namespace cl::gl {

namespace {

// loop_budget.glsl's uniform location.
constexpr GLint kLoopBudgetLocation = 15;

// The SIMD width the renderer string names ("…, 256 bits)"), or 0.
int vectorBits(std::string_view renderer) {
  const std::size_t at = renderer.find(" bits)");
  if (at == std::string_view::npos) return 0;
  std::size_t begin = at;
  while (begin > 0 && renderer[begin - 1] >= '0' && renderer[begin - 1] <= '9') --begin;
  int bits = 0;
  std::from_chars(renderer.data() + begin, renderer.data() + at, bits);
  return bits;
}

}  // namespace

int loopBudgetFor(std::string_view renderer) {
  if (renderer.find("llvmpipe") == std::string_view::npos) return std::numeric_limits<int>::max();
  const int bits = vectorBits(renderer);
  const int lanes = bits >= 32 ? bits / 32 : 8;
  return std::max(1, kLlvmpipeLoopLimit / (2 * lanes));
}

int loopBudget() {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return loopBudgetFor(renderer ? std::string_view(renderer) : std::string_view());
}

void setLoopBudget(int budget) {
  glUniform2i(kLoopBudgetLocation, budget, 2);
}

}  // namespace cl::gl
