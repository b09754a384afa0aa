// The driver's loop limit and the budget the volume kernels keep under it
// (shaders/common/loop_budget.glsl, node/gl/loop_budget.hpp). On llvmpipe every loop of an
// invocation ends once 65 535 iterations of all its loops have run; the sentinel must see it, and
// a kernel that stays within its budget must not reach it.
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "core/embedded_file.hpp"
#include "node/gl/check.hpp"
#include "node/gl/loop_budget.hpp"
#include "node/gl/objects.hpp"
#include "tests/gl/gl_environment.hpp"

namespace cl {
namespace {

TEST(LoopBudget, FromTheRendererString) {
  // Half the limit over the lanes of the SIMD width the string gives.
  EXPECT_EQ(gl::loopBudgetFor("llvmpipe (LLVM 15.0.6, 256 bits)"), 65535 / 16);
  EXPECT_EQ(gl::loopBudgetFor("llvmpipe (LLVM 15.0.6, 128 bits)"), 65535 / 8);
  EXPECT_EQ(gl::loopBudgetFor("llvmpipe (LLVM 17.0.6, 512 bits)"), 65535 / 32);
  EXPECT_EQ(gl::loopBudgetFor("llvmpipe"), 65535 / 16);  // no width: 8 lanes
  EXPECT_EQ(gl::loopBudgetFor("NVIDIA H100 80GB HBM3/PCIe/SSE2"), std::numeric_limits<int>::max());
}

// A loop of `iterations` in every invocation of one work group of 8, then the sentinel: what the
// loop counted and whether the sentinel saw the limit.
std::array<std::uint32_t, 2> runLoop(int iterations) {
  std::string source = "#version 450 core\n";
  for (const EmbeddedFile& f : embeddedShaders())
    if (f.path == "common/loop_budget.glsl") source += f.text;
  source += R"(
layout(local_size_x = 8) in;
layout(std430, binding = 0) writeonly buffer Out { uint result[]; };
layout(location = 0) uniform int iterations;
void main() {
  uint n = 0u;
  for (int i = 0; i < iterations; ++i) ++n;
  bool reached = loopLimitReached();
  if (gl_LocalInvocationIndex == 0u) {
    result[0] = n;
    result[1] = reached ? 1u : 0u;
  }
}
)";
  const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  EXPECT_EQ(ok, GL_TRUE);
  const GLuint program = glCreateProgram();
  glAttachShader(program, shader);
  glLinkProgram(program);
  glDeleteShader(shader);
  gl::Buffer out = gl::Buffer::create();
  glNamedBufferStorage(out.id(), 8, nullptr, GL_DYNAMIC_STORAGE_BIT);
  glUseProgram(program);
  glUniform1i(0, iterations);
  gl::setLoopBudget(gl::loopBudget());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, out.id());
  glDispatchCompute(1, 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::array<std::uint32_t, 2> result{};
  glGetNamedBufferSubData(out.id(), 0, 8, result.data());
  glDeleteProgram(program);
  gl::checkGl("the loop-limit probe");
  return result;
}

TEST(LoopBudget, TheSentinelSeesTheDriversLimit) {
  (void)testing::GlEnvironment::context();
  const bool llvmpipe = gl::loopBudget() < std::numeric_limits<int>::max();
  // Well under the limit: the loop runs to its end and the sentinel sees nothing.
  const std::array<std::uint32_t, 2> short_ = runLoop(1000);
  EXPECT_EQ(short_[0], 1000u);
  EXPECT_EQ(short_[1], 0u);
  // Past it: on llvmpipe the loop stops at the limit, silently, and the sentinel says so.
  const std::array<std::uint32_t, 2> long_ = runLoop(100000);
  std::printf("a loop of 100000 iterations ran %u (sentinel %u)\n", long_[0], long_[1]);
  if (!llvmpipe) {
    EXPECT_EQ(long_[0], 100000u);
    EXPECT_EQ(long_[1], 0u);
    GTEST_SKIP() << "not llvmpipe: no loop limit to see";
  }
  EXPECT_LE(long_[0], static_cast<std::uint32_t>(gl::kLlvmpipeLoopLimit));
  EXPECT_EQ(long_[1], 1u);
}

}  // namespace
}  // namespace cl
