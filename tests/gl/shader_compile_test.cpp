// Every embedded program compiles and links on this driver, and a compile error in an included
// file is reported at that file's line (the driver's real log format, mapped by #line).
#include <gtest/gtest.h>

#include <string>

#include "core/errors.hpp"
#include "node/gl/program.hpp"
#include "tests/gl/gl_environment.hpp"

namespace cl {
namespace {

TEST(Shaders, AllProgramsBuild) {
  EXPECT_NO_THROW((void)gl::Program::graphics("shadow.vert", ""));
  EXPECT_NO_THROW((void)gl::Program::graphics("gbuffer.vert", "gbuffer.frag"));
  // Every variant the config can select: the AO methods and the transfers.
  for (int method = 0; method <= 5; ++method)
    EXPECT_NO_THROW(
        (void)gl::Program::compute("ao/ao.comp", {{"AO_METHOD", std::to_string(method)}}))
        << "AO_METHOD " << method;
  EXPECT_NO_THROW((void)gl::Program::compute("ao/ao_blur.comp"));
  for (const char* enabled : {"0", "1"})
    for (int transfer = 0; transfer <= 2; ++transfer)
      EXPECT_NO_THROW((void)gl::Program::compute(
          "lighting.comp", {{"AO_ENABLED", enabled}, {"AO_TRANSFER", std::to_string(transfer)}}))
          << "AO_TRANSFER " << transfer;
  // The medium's programs for every sampler, with and without runs of majorant cells and of
  // control cells (and, the same switch, in a brick of brick mode and with camera paths' forced
  // collisions), every camera and shadow transmittance estimator; MAX_BATCH as VolumePass gives
  // it to volume.comp.
  for (const char* program :
       {"volume/volume.comp", "volume/light_map.comp", "volume/probe.comp", "volume/forward.comp"})
    for (int sampler = 1; sampler <= 3; ++sampler)
      for (const char* runs : {"0", "1"})
        for (int camera = 1; camera <= 4; ++camera)
          for (int shadow = 1; shadow <= 4; ++shadow) {
            const std::string c = std::to_string(camera), s = std::to_string(shadow);
            EXPECT_NO_THROW(
                (void)gl::Program::compute(program, {{"VOLUME_SAMPLER", std::to_string(sampler)},
                                                     {"MAJORANT_RUNS", runs},
                                                     {"CONTROL_RUNS", runs},
                                                     {"BRICK_MODE", runs},
                                                     {"FORCED_CAMERA", runs},
                                                     {"MAX_BATCH", "64"},
                                                     {"CAMERA_TRANSMITTANCE", c},
                                                     {"SHADOW_TRANSMITTANCE", s}}))
                << program << ", VOLUME_SAMPLER " << sampler << ", runs " << runs
                << ", CAMERA_TRANSMITTANCE " << c << ", SHADOW_TRANSMITTANCE " << s;
          }
}

TEST(Shaders, ErrorInIncludedFileNamesItsLine) {
  // The layout loadShader produces: file 0 includes file 1 at its line 2.
  const std::string source =
      "#version 450 core\n#line 1 1\nfloat f() { return 1.0; }\nfloat g() { return undeclared; }\n"
      "#line 3 0\nvoid main() {}\n";
  GLuint shader = glCreateShader(GL_FRAGMENT_SHADER);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_TRUE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  ASSERT_EQ(ok, GL_FALSE);
  char log[4096] = {};
  glGetShaderInfoLog(shader, sizeof log, nullptr, log);
  glDeleteShader(shader);
  const std::string mapped = gl::annotateShaderLog(log, {"main.frag", "common/inc.glsl"});
  EXPECT_NE(mapped.find("shaders/common/inc.glsl:2:"), std::string::npos) << log << "\n" << mapped;
}

}  // namespace
}  // namespace cl
