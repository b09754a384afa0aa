#include "node/passes/volume_params.hpp"

#include <array>
#include <utility>

#include "mpi/errors.hpp"

namespace cl {

namespace {

constexpr std::array<std::pair<VolumeSource, const char*>, 6> kSources = {{
    {VolumeSource::kNone, "none"},
    {VolumeSource::kFile, "file"},
    {VolumeSource::kBox, "box"},
    {VolumeSource::kRamp, "ramp"},
    {VolumeSource::kShell, "shell"},
    {VolumeSource::kCloud, "cloud"},
}};
constexpr std::array<std::pair<FreePathSampler, const char*>, 3> kSamplers = {{
    {FreePathSampler::kRaymarch, "raymarch"},
    {FreePathSampler::kWoodcock, "woodcock"},
    {FreePathSampler::kMajorantGrid, "majorant-grid"},
}};

}  // namespace

std::string volumeSourceName(VolumeSource s) {
  for (const auto& [value, name] : kSources)
    if (value == s) return name;
  throw InternalError("unknown volume source");
}

VolumeSource volumeSourceFromName(const std::string& name) {
  for (const auto& [value, n] : kSources)
    if (name == n) return value;
  throw InternalError("unknown volume type '" + name + "'");
}

std::string samplerName(FreePathSampler s) {
  for (const auto& [value, name] : kSamplers)
    if (value == s) return name;
  throw InternalError("unknown free-path sampler");
}

FreePathSampler samplerFromName(const std::string& name) {
  for (const auto& [value, n] : kSamplers)
    if (name == n) return value;
  throw InternalError("unknown free-path sampler '" + name + "'");
}

}  // namespace cl
