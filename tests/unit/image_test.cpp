// Images of named channels: a crop copies exactly its region, and channels are found by name.
#include <gtest/gtest.h>

#include "compositor/image.hpp"

namespace cl::compositor {
namespace {

TEST(Image, CropCopiesItsRegion) {
  Image frame(7, 5, {"R", "Z"}, -1.0f);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      frame.at(4 + x, 3 + y, 0) = static_cast<float>(10 * y + x);
      frame.at(4 + x, 3 + y, 1) = 0.5f;
    }
  const Image back = frame.crop({4, 3, 3, 2});
  ASSERT_EQ(back.width(), 3);
  ASSERT_EQ(back.height(), 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      EXPECT_EQ(back.at(x, y, 0), static_cast<float>(10 * y + x));
      EXPECT_EQ(back.at(x, y, 1), 0.5f);
    }
  EXPECT_EQ(frame.at(3, 3, 0), -1.0f);
  EXPECT_EQ(frame.channelIndex("Z"), 1);
  EXPECT_EQ(frame.channelIndex("G"), -1);
}

}  // namespace
}  // namespace cl::compositor
