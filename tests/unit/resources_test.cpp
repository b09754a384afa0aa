// Resource limits (node/resources.hpp): sizes against GL limits, the frame's memory estimate, and
// the volume's downsampling factor.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.hpp"
#include "node/app/resources.hpp"
#include "node/config/config.hpp"

namespace cl {
namespace {

gl::Limits llvmpipeLike() {
  gl::Limits l;
  l.maxTexture2D = 16384, l.maxTexture3D = 2048;
  l.maxFramebufferWidth = l.maxFramebufferHeight = 16384;
  l.maxViewportWidth = l.maxViewportHeight = 16384;
  return l;
}

std::string sizeError(const std::string& toml) {
  try {
    checkSizeLimits(parseConfig(toml, "r.toml"), llvmpipeLike(), "llvmpipe");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Resources, SizesBeyondTheGlLimitsNameTheirKey) {
  EXPECT_EQ(sizeError("[image]\nwidth = 16384\nheight = 16384\n"), "");
  EXPECT_NE(sizeError("[image]\nwidth = 16385\n").find("image.width: 16385 exceeds what llvmpipe"),
            std::string::npos);
  EXPECT_NE(sizeError("[image]\nheight = 20000\n").find("image.height: 20000"), std::string::npos);
  EXPECT_NE(sizeError("[sun]\nshadow_map_size = 32768\n").find("sun.shadow_map_size: 32768"),
            std::string::npos);
  gl::Limits narrow = llvmpipeLike();
  narrow.maxViewportWidth = 8192;  // the least of the limits counts
  EXPECT_THROW(checkSizeLimits(parseConfig("[image]\nwidth = 9000\n", "r.toml"), narrow, "x"),
               InputError);
}

TEST(Resources, FrameMemoryGrowsWithThePixelsAndCountsTheRootsFrame) {
  const Config small = parseConfig("[image]\nwidth = 400\nheight = 300\n", "r.toml");
  const Config large = parseConfig("[image]\nwidth = 800\nheight = 600\n", "r.toml");
  const Region tileS{0, 0, 200, 300}, tileL{0, 0, 400, 600};
  const MemoryNeed s = frameMemory(small, tileS, false, false, 0);
  const MemoryNeed l = frameMemory(large, tileL, false, false, 0);
  const std::int64_t shadow = 2048LL * 2048 * 4;  // the default shadow map, the same in both
  EXPECT_EQ(l.device - shadow, 4 * (s.device - shadow));
  EXPECT_EQ(l.host, 4 * s.host);
  // The G-buffer alone is 24 bytes a pixel of the whole image on every rank.
  EXPECT_GE(s.device, 400LL * 300 * 24 + shadow);
  // The root also holds the whole frame (22 float channels) and its display image.
  EXPECT_GE(frameMemory(small, tileS, false, true, 0).host - s.host, 400LL * 300 * 88);
  // A 16384² frame needs more than a 24 GiB machine has.
  const Config huge = parseConfig("[image]\nwidth = 16384\nheight = 16384\n", "r.toml");
  EXPECT_GT(frameMemory(huge, {0, 0, 16384, 8192}, false, true, 0).device, 24LL << 30);
}

TEST(Resources, VolumesAreDownsampledToFitTheTextureLimitAndTheMemory) {
  VolumeSettings v;
  EXPECT_EQ(volumeDownsampleFactor({100, 80, 60}, v, 2048, -1), 1);
  // Longer than 2048 voxels: the smallest factor whose block (voxels / f plus its ghost) fits.
  const int f = volumeDownsampleFactor({4100, 30, 30}, v, 2048, -1);
  EXPECT_EQ(f, 3);  // 4100 / 2 + 3 = 2053 > 2048
  // A memory budget: 1024³ voxels at 8 bytes (density and majorants) are 8 GiB; with 200 MiB
  // left, the smallest factor that fits is 4 (259³ voxels: 139 MB; at 3, 345³: 329 MB).
  const std::int64_t budget = 200LL << 20;
  const int g = volumeDownsampleFactor({1024, 1024, 1024}, v, 2048, budget);
  EXPECT_EQ(g, 4);
  EXPECT_LE(volumeDeviceBytes(glm::ivec3(1024 / 4 + 3), v), budget);
  EXPECT_GT(volumeDeviceBytes(glm::ivec3((1024 + 2) / 3 + 3), v), budget);
  // No memory left at all: an error that names the settings.
  try {
    (void)volumeDownsampleFactor({512, 512, 512}, v, 2048, 0);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("volume.light_map"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cl
