// Headless EGL: an OpenGL 4.5 core context on the device platform, and the surfaceless fallback.
#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/errors.hpp"
#include "tests/gl/gl_environment.hpp"

namespace cl {
namespace {

TEST(Egl, DevicePlatformGivesGl45Core) {
  const gl::ContextInfo& info = testing::GlEnvironment::context().info();
  EXPECT_EQ(info.platform, "device");
  EXPECT_GE(info.deviceIndex, 0);
  EXPECT_FALSE(info.renderer.empty());
  EXPECT_GE(epoxy_gl_version(), 45) << info.version;
  EXPECT_NE(info.version.find("Core"), std::string::npos) << info.version;
  GLint computeInvocations = 0;
  glGetIntegerv(GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS, &computeInvocations);
  EXPECT_GE(computeInvocations, 64);  // the passes' 8×8 work groups
}

TEST(Egl, SurfacelessFallbackWorks) {
  setenv("CLUSTERLIGHT_EGL_PLATFORM", "surfaceless", 1);
  {
    gl::EglContext surfaceless({0, false});
    EXPECT_EQ(surfaceless.info().platform, "surfaceless");
    EXPECT_GE(epoxy_gl_version(), 45);
  }
  unsetenv("CLUSTERLIGHT_EGL_PLATFORM");
  testing::GlEnvironment::context().makeCurrent();
}

TEST(Egl, BadDeviceIndexIsBadInput) {
  setenv("CLUSTERLIGHT_EGL_DEVICE", "99", 1);
  EXPECT_THROW(gl::EglContext(gl::ContextOptions{0, false}), InputError);
  unsetenv("CLUSTERLIGHT_EGL_DEVICE");
  testing::GlEnvironment::context().makeCurrent();
}

}  // namespace
}  // namespace cl
