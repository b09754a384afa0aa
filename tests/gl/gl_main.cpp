#include <gtest/gtest.h>

#include "tests/gl/gl_environment.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new cl::testing::GlEnvironment);
  return RUN_ALL_TESTS();
}
