#pragma once
// Text files compiled into the executable (cmake/embed_files.cmake): the shaders and the default
// scene, so the binary needs nothing outside itself at run time.
#include <span>
#include <string_view>

namespace cl {

struct EmbeddedFile {
  std::string_view path;  // relative to its folder: "gbuffer.frag", "default.toml"
  std::string_view text;
};

std::span<const EmbeddedFile> embeddedShaders();
std::span<const EmbeddedFile> embeddedConfigs();

}  // namespace cl
