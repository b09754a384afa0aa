#pragma once
// The channels of a rendered frame, one schema: their names (as the EXR carries them, documented
// in configs/README.md) and offsets, used by the renderer's read-back, the compositor's layouts,
// the output, the stats and the tests.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "compositor/pixel_layout.hpp"

namespace cl::channels {

// A run of consecutive channels of the frame.
struct Group {
  int offset;
  int count;
};

// The frame: colour, the G-buffer's attributes, the ambient pass, the light shafts, the medium.
inline constexpr Group kColor{0, 4};     // R, G, B, A
inline constexpr Group kDepth{4, 1};     // Z: view depth, +inf where nothing was hit
inline constexpr Group kNormal{5, 3};    // normal.X, .Y, .Z (view space)
inline constexpr Group kAlbedo{8, 3};    // albedo.R, .G, .B
inline constexpr Group kAmbient{11, 4};  // ao, transfer.R, .G, .B (the lighting pass's AOVs)
inline constexpr Group kScatter{15, 3};  // scatter.R, .G, .B (light shafts)
inline constexpr Group kVolume{18, 4};   // volume.R, .G, .B (its radiance L), volume.T
inline constexpr int kFrameCount = 22;

inline constexpr std::array<std::string_view, kFrameCount> kFrameNames = {
    "R",          "G",          "B",          "A",         "Z",         "normal.X",
    "normal.Y",   "normal.Z",   "albedo.R",   "albedo.G",  "albedo.B",  "ao",
    "transfer.R", "transfer.G", "transfer.B", "scatter.R", "scatter.G", "scatter.B",
    "volume.R",   "volume.G",   "volume.B",   "volume.T"};
static_assert(kVolume.offset + kVolume.count == kFrameCount, "the groups tile the frame");
static_assert(kColor.offset + kColor.count == kDepth.offset &&
                  kDepth.offset + 1 == kNormal.offset && kNormal.offset + 3 == kAlbedo.offset &&
                  kAlbedo.offset + 3 == kAmbient.offset && kAmbient.offset + 4 == kScatter.offset &&
                  kScatter.offset + 3 == kVolume.offset,
              "the groups follow each other");

// The G-buffer as the compositor carries it: Z, normal, albedo (float channels; background = the
// layout's identity, Z = +inf).
inline constexpr Group kGbufferDepth{0, 1};
inline constexpr Group kGbufferNormal{1, 3};
inline constexpr Group kGbufferAlbedo{4, 3};
inline constexpr int kGbufferCount = 7;

}  // namespace cl::channels

namespace cl {

// The channels of a rendered frame, in order (channels::kFrameNames).
[[nodiscard]] const std::vector<std::string>& frameChannels();

// The G-buffer fragment's layout: the frame's Z, normal and albedo channels, in that order.
[[nodiscard]] const compositor::PixelLayout& gbufferLayout();

// The second depth layer's fragment (ao.second_layer): one float "Z", +inf where there is none,
// joined by the depth operator (a minimum).
[[nodiscard]] const compositor::PixelLayout& backLayerLayout();

// The volume fragment's layout, floats: premultiplied R, G, B (the medium's radiance L) and
// A = 1 − T, joined with over in front-to-back brick order.
[[nodiscard]] const compositor::PixelLayout& volumeLayout();

}  // namespace cl
