// Images of named channels: paste and crop are exact inverses.
#include <gtest/gtest.h>

#include "compositor/image.hpp"

namespace cl::compositor {
namespace {

TEST(Image, PasteThenCropGivesTheSource) {
  Image frame(7, 5, {"R", "Z"}, -1.0f);
  Image tile(3, 2, {"R", "Z"});
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      tile.at(x, y, 0) = static_cast<float>(10 * y + x);
      tile.at(x, y, 1) = 0.5f;
    }
  frame.paste(tile, 4, 3);
  const Image back = frame.crop({4, 3, 3, 2});
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) EXPECT_EQ(back.at(x, y, 0), tile.at(x, y, 0));
  EXPECT_EQ(frame.at(3, 3, 0), -1.0f);
  EXPECT_EQ(frame.channelIndex("Z"), 1);
  EXPECT_EQ(frame.channelIndex("G"), -1);
}

}  // namespace
}  // namespace cl::compositor
