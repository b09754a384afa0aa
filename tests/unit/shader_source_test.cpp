// Shader sources: includes expanded with #line bookkeeping, compiler logs mapped back to files.
#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "node/gl/shader_source.hpp"

namespace cl::gl {
namespace {

TEST(ShaderSource, IncludesAreExpandedWithLineDirectives) {
  const ShaderSource s = loadShader("lighting.comp", {{"VARIANT", "2"}});
  ASSERT_GE(s.files.size(), 2u);
  EXPECT_EQ(s.files[0], "lighting.comp");
  EXPECT_EQ(s.files[1], "common/frame.glsl");
  EXPECT_EQ(s.text.rfind("#version 450 core\n", 0), 0u);
  EXPECT_NE(s.text.find("#define VARIANT 2\n"), std::string::npos);
  EXPECT_NE(s.text.find("#line 1 1\n"), std::string::npos);
  EXPECT_NE(s.text.find("FrameBlock"), std::string::npos);
  EXPECT_EQ(s.text.find("#include"), std::string::npos);
}

TEST(ShaderSource, MissingFileIsAnError) {
  EXPECT_THROW((void)loadShader("no_such.frag"), InternalError);
}

TEST(ShaderSource, MesaAndNvidiaLogsAreMapped) {
  const std::vector<std::string> files = {"a.frag", "common/b.glsl"};
  const std::string mesa = annotateShaderLog("1:12(5): error: `x' undeclared\n", files);
  EXPECT_EQ(mesa, "shaders/common/b.glsl:12: error: `x' undeclared\n");
  const std::string nv = annotateShaderLog("0(7) : error C1008: undefined variable\n", files);
  EXPECT_EQ(nv, "shaders/a.frag:7: error C1008: undefined variable\n");
  EXPECT_EQ(annotateShaderLog("plain text\n", files), "plain text\n");
}

}  // namespace
}  // namespace cl::gl
