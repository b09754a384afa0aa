#pragma once
// The GL tests share one EGL context (llvmpipe on CI), created before the first test.
#include <gtest/gtest.h>

#include <memory>

#include "node/gl/egl_context.hpp"

namespace cl::testing {

class GlEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    context_ = std::make_unique<gl::EglContext>(gl::ContextOptions{0, true});
  }
  void TearDown() override { context_.reset(); }
  static gl::EglContext& context() { return *context_; }

 private:
  static inline std::unique_ptr<gl::EglContext> context_;
};

}  // namespace cl::testing
