#pragma once
// Output files through OpenImageIO. Each is written under a temporary name in the target folder and
// renamed when complete, so a failed run leaves no partial file behind.
#include <string>
#include <vector>

#include "compositor/image.hpp"

namespace cl {

// Bad input (InputError) unless `path` ends in .exr and its folder exists and is writable.
void checkOutputPath(const std::string& path);

// The PNG beside an EXR: "out/a.exr" → "out/a.png".
[[nodiscard]] std::string pngPathFor(const std::string& exrPath);

// Display-referred linear R, G, B (the first three channels) to 8-bit sRGB.
[[nodiscard]] std::vector<unsigned char> srgb8(const compositor::Image& display);

// A simple display transform for images without post-processing (test mismatch images):
// exposure, L/(1+L) on luminance, sRGB.
[[nodiscard]] std::vector<unsigned char> toneMapSrgb8(const compositor::Image& image,
                                                      float exposure);

// Writes `text` to `path` under a temporary name, renamed when complete. InputError on failure.
void writeTextFile(const std::string& path, const std::string& text);

struct OutputFiles {
  std::string exr, png;
};
// Writes every channel of `image` as float EXR (with `attributes` as string metadata) and the PNG
// (unless files.png is empty) — `display`'s display-referred linear R, G, B sRGB-encoded, or
// without it toneMapSrgb8(image, 1); both appear together or neither does.
// Throws InputError on I/O failure.
void writeOutputs(const compositor::Image& image, const OutputFiles& files,
                  const compositor::Image* display,
                  const std::vector<std::pair<std::string, std::string>>& attributes);

}  // namespace cl
