#include "node/app/output.hpp"

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/errors.hpp"
#include "node/app/partial_files.hpp"

namespace cl {

namespace fs = std::filesystem;

namespace {

std::string temporaryName(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".partial-" + std::to_string(getpid())))
      .string();
}

void commit(const std::string& temp, const std::string& path) {
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw InputError(path + ": cannot move the finished file into place: " + ec.message());
  }
}

float srgbEncode(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  return linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

// Writes with OpenImageIO in the named format to `temp`; a failure (the folder was checked up
// front: a full disk, an I/O error) throws EnvironmentError.
void writeWithOiio(const std::string& format, const std::string& temp, const OIIO::ImageSpec& spec,
                   OIIO::TypeDesc type, const void* pixels, const std::string& finalPath) {
  auto out = OIIO::ImageOutput::create(format);
  if (!out) throw EnvironmentError("OpenImageIO has no " + format + " writer: " + OIIO::geterror());
  if (!out->open(temp, spec) || !out->write_image(type, pixels) || !out->close()) {
    const std::string why = out->geterror();
    std::error_code ec;
    fs::remove(temp, ec);
    throw EnvironmentError(finalPath + ": cannot write image: " + why);
  }
}

}  // namespace

void checkOutputPath(const std::string& path) {
  const fs::path p(path);
  if (p.extension() != ".exr") throw InputError(path + ": the output must be an .exr file");
  if (p.filename() == ".exr") throw InputError(path + ": the output needs a file name");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(path + ": the output folder '" + dir.string() + "' does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw InputError(path + ": the output folder '" + dir.string() + "' is not writable");
  if (fs::is_directory(p, ec)) throw InputError(path + ": is a folder");
  // Permission bits do not tell root about a read-only file system (or /proc): create a file, now,
  // rather than learn at the end of a long render that the output cannot be written.
  const fs::path probe = dir / (".clusterlight-probe-" + std::to_string(getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
    throw InputError(path + ": cannot create files in the output folder '" + dir.string() + "' (" +
                     std::strerror(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

std::string pngPathFor(const std::string& exrPath) {
  fs::path p(exrPath);
  p.replace_extension(".png");
  return p.string();
}

std::vector<unsigned char> srgb8(const compositor::Image& display) {
  std::vector<unsigned char> out(static_cast<std::size_t>(display.width()) * display.height() * 3);
  for (int y = 0; y < display.height(); ++y)
    for (int x = 0; x < display.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = display.at(x, y, c);
        out[(static_cast<std::size_t>(y) * display.width() + x) * 3 + c] =
            static_cast<unsigned char>(
                std::lround((std::isfinite(v) ? srgbEncode(v) : 0.0f) * 255.0f));
      }
  return out;
}

std::vector<unsigned char> toneMapSrgb8(const compositor::Image& image, float exposure) {
  std::vector<unsigned char> out(static_cast<std::size_t>(image.width()) * image.height() * 3);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const float r = exposure * image.at(x, y, 0), g = exposure * image.at(x, y, 1),
                  b = exposure * image.at(x, y, 2);
      const float luminance = 0.2126f * r + 0.7152f * g + 0.0722f * b;
      const float scale = luminance > 0.0f ? 1.0f / (1.0f + luminance) : 0.0f;
      const float rgb[3] = {r * scale, g * scale, b * scale};
      for (int c = 0; c < 3; ++c) {
        const float v = std::isfinite(rgb[c]) ? srgbEncode(rgb[c]) : 0.0f;
        out[(static_cast<std::size_t>(y) * image.width() + x) * 3 + c] =
            static_cast<unsigned char>(std::lround(v * 255.0f));
      }
    }
  return out;
}

namespace {

// A text file under its temporary name; throws EnvironmentError (removing it) on failure.
void writeTemporaryText(const std::string& temp, const std::string& path, const std::string& text) {
  std::ofstream out(temp, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw EnvironmentError(path + ": cannot write file");
  }
}

}  // namespace

void writeTextFile(const std::string& path, const std::string& text) {
  const std::string temp = temporaryName(path);
  const PartialFile partial(temp);
  writeTemporaryText(temp, path, text);
  commit(temp, path);
}

void writeOutputs(const compositor::Image& image, const OutputFiles& files,
                  const compositor::Image* display,
                  const std::vector<std::pair<std::string, std::string>>& attributes) {
  // Everything is written under temporary names first; only when all are complete are they
  // renamed into place, so a failure leaves none of them behind.
  std::vector<std::pair<std::string, std::string>> written;  // temp → final
  std::vector<std::unique_ptr<PartialFile>> partial;         // until they are in place
  auto cleanUp = [&] {
    std::error_code ec;
    for (const auto& [temp, path] : written) fs::remove(temp, ec);
  };
  try {
    OIIO::ImageSpec exrSpec(image.width(), image.height(), image.channelCount(),
                            OIIO::TypeDesc::FLOAT);
    exrSpec.channelnames = image.channels();
    exrSpec.alpha_channel = image.channelIndex("A");
    exrSpec.z_channel = image.channelIndex("Z");
    exrSpec.attribute("compression", "zip");
    for (const auto& [key, value] : attributes) exrSpec.attribute(key, value);
    written.emplace_back(temporaryName(files.exr), files.exr);
    partial.push_back(std::make_unique<PartialFile>(written.back().first));
    writeWithOiio("openexr", written.back().first, exrSpec, OIIO::TypeDesc::FLOAT,
                  image.data().data(), files.exr);

    if (!files.png.empty()) {
      const auto srgb = display ? srgb8(*display) : toneMapSrgb8(image, 1.0f);
      OIIO::ImageSpec pngSpec(image.width(), image.height(), 3, OIIO::TypeDesc::UINT8);
      written.emplace_back(temporaryName(files.png), files.png);
      partial.push_back(std::make_unique<PartialFile>(written.back().first));
      writeWithOiio("png", written.back().first, pngSpec, OIIO::TypeDesc::UINT8, srgb.data(),
                    files.png);
    }
  } catch (...) {
    cleanUp();
    throw;
  }
  for (const auto& [temp, path] : written) commit(temp, path);
}

}  // namespace cl
