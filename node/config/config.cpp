#include "node/config/config.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "core/embedded_file.hpp"
#include "core/errors.hpp"
#include "node/config/config_reader.hpp"
#include "node/scene/camera_path.hpp"

namespace cl {

namespace {

// Each setting's range is written beside its default (node/settings/). What a GPU can render is
// checked against its GL limits later (node/app/resources.hpp).

ImageSettings readImage(ConfigReader& r) {
  ImageSettings s;
  s.width = static_cast<int>(r.integer("image.width", s.width, ImageSettings::kWidthRange));
  s.height = static_cast<int>(r.integer("image.height", s.height, ImageSettings::kHeightRange));
  return s;
}

// Why a camera has no view: its look-at at its eye, or looking along up (a zero up included).
enum class CameraFault { kNone, kAtEye, kAlongUp };
CameraFault cameraFault(const CameraSettings& s) {
  const glm::vec3 forward = s.lookAt - s.position;
  if (!(glm::length(forward) >= 1e-6f)) return CameraFault::kAtEye;
  if (!(glm::length(glm::cross(glm::normalize(forward), glm::normalize(s.up))) >= 1e-4f))
    return CameraFault::kAlongUp;
  return CameraFault::kNone;
}

CameraSettings readCamera(ConfigReader& r) {
  CameraSettings s;
  s.position = r.vec3("camera.position", s.position, CameraSettings::kPositionRange);
  s.lookAt = r.vec3("camera.look_at", s.lookAt, CameraSettings::kLookAtRange);
  s.up = r.vec3("camera.up", s.up, CameraSettings::kUpRange);
  s.fovYDegrees =
      static_cast<float>(r.real("camera.fov_y", s.fovYDegrees, CameraSettings::kFovYDegreesRange));
  s.nearPlane =
      static_cast<float>(r.real("camera.near", s.nearPlane, CameraSettings::kNearPlaneRange));
  s.farPlane = static_cast<float>(r.real("camera.far", s.farPlane, CameraSettings::kFarPlaneRange));
  const CameraFault fault = cameraFault(s);
  if (fault == CameraFault::kAtEye) r.fail("camera.look_at", "must differ from camera.position");
  if (glm::length(s.up) < 1e-6f) r.fail("camera.up", "must not be zero");
  if (fault == CameraFault::kAlongUp)
    r.fail("camera.up", "must not be parallel to the view direction");
  if (s.farPlane <= s.nearPlane) r.fail("camera.far", "must be greater than camera.near");
  return s;
}

SequenceSettings readSequence(ConfigReader& r, const CameraSettings& camera) {
  SequenceSettings s;
  s.frames =
      static_cast<int>(r.integer("sequence.frames", s.frames, SequenceSettings::kFramesRange));
  s.path = r.choice("sequence.path", s.path, kCameraPaths);
  s.orbitDegrees = static_cast<float>(
      r.real("sequence.degrees", s.orbitDegrees, SequenceSettings::kOrbitDegreesRange));
  s.writeBehind = r.choice("sequence.write_behind", s.writeBehind, kWriteBehindModes);
  // Keyframes are read (and checked) whichever the path, so that --set sequence.path switches.
  const std::size_t count = r.tableCount("sequence.keyframe");
  if (s.path == CameraPath::kKeyframes && count == 0)
    r.fail("sequence.keyframe", "path \"keyframes\" needs [[sequence.keyframe]]s");
  for (std::size_t i = 0; i < count; ++i) {
    const std::string p = "sequence.keyframe[" + std::to_string(i) + "]";
    Keyframe k;
    k.frame = static_cast<int>(r.integer(p + ".frame", std::nullopt, Keyframe::kFrameRange));
    if (!s.keyframes.empty() && k.frame <= s.keyframes.back().frame)
      r.fail(p + ".frame", "must be greater than the keyframe before's (" +
                               std::to_string(s.keyframes.back().frame) + ")");
    k.position = r.vec3(p + ".position", camera.position, CameraSettings::kPositionRange);
    k.lookAt = r.vec3(p + ".look_at", camera.lookAt, CameraSettings::kLookAtRange);
    k.fovYDegrees = static_cast<float>(
        r.real(p + ".fov_y", camera.fovYDegrees, CameraSettings::kFovYDegreesRange));
    s.keyframes.push_back(k);
  }
  // Every frame's camera must be a camera (a spline can pass through its look_at).
  for (int f = 0; f < s.frames; ++f)
    if (const CameraFault fault = cameraFault(cameraAt(camera, s, f)); fault != CameraFault::kNone)
      r.fail(s.path == CameraPath::kOrbit ? "sequence.degrees" : "sequence.keyframe",
             "the camera of frame " + std::to_string(f) + ": " +
                 (fault == CameraFault::kAtEye
                      ? "look_at must differ from the camera's position"
                      : "camera.up must not be parallel to the view direction"));
  return s;
}

SunSettings readSun(ConfigReader& r) {
  SunSettings s;
  s.direction = r.vec3("sun.direction", s.direction, SunSettings::kDirectionRange);
  if (glm::length(s.direction) < 1e-6f) r.fail("sun.direction", "must not be zero");
  s.direction = glm::normalize(s.direction);
  s.irradiance = r.vec3("sun.color", s.irradiance, SunSettings::kIrradianceRange);
  s.shadowMapSize = static_cast<int>(
      r.integer("sun.shadow_map_size", s.shadowMapSize, SunSettings::kShadowMapSizeRange));
  return s;
}

Transform readTransform(ConfigReader& r, const std::string& p) {
  Transform t;
  t.translate = r.vec3(p + ".translate", t.translate, Transform::kTranslateRange);
  t.rotateDegrees = r.vec3(p + ".rotate", t.rotateDegrees, Transform::kRotateDegreesRange);
  t.scale = r.scalarOrVec3(p + ".scale", t.scale, Transform::kScaleRange);
  return t;
}

float real(ConfigReader& r, const std::string& key, float fallback, const Range& range) {
  return static_cast<float>(r.real(key, fallback, range));
}

Shape readShape(ConfigReader& r, const std::string& p, const std::string& type,
                const std::filesystem::path& baseDir) {
  if (type == "box") {
    BoxShape s;
    s.size = r.vec3(p + ".size", s.size, BoxShape::kSizeRange);
    for (int i = 0; i < 3; ++i)
      if (s.size[i] <= 0.0f) r.fail(p + ".size", "every extent must be > 0");
    return s;
  }
  if (type == "plane") {
    PlaneShape s;
    s.width = real(r, p + ".width", s.width, PlaneShape::kWidthRange);
    s.depth = real(r, p + ".depth", s.depth, PlaneShape::kDepthRange);
    return s;
  }
  if (type == "sphere") {
    SphereShape s;
    s.radius = real(r, p + ".radius", s.radius, SphereShape::kRadiusRange);
    s.segments =
        static_cast<int>(r.integer(p + ".segments", s.segments, SphereShape::kSegmentsRange));
    return s;
  }
  if (type == "cylinder") {
    CylinderShape s;
    s.radius = real(r, p + ".radius", s.radius, CylinderShape::kRadiusRange);
    s.height = real(r, p + ".height", s.height, CylinderShape::kHeightRange);
    s.segments =
        static_cast<int>(r.integer(p + ".segments", s.segments, CylinderShape::kSegmentsRange));
    return s;
  }
  if (type == "arch") {
    ArchShape s;
    s.width = real(r, p + ".width", s.width, ArchShape::kWidthRange);
    s.height = real(r, p + ".height", s.height, ArchShape::kHeightRange);
    s.thickness = real(r, p + ".thickness", s.thickness, ArchShape::kThicknessRange);
    s.span = real(r, p + ".span", s.span, ArchShape::kSpanRange);
    s.spring = static_cast<float>(r.real(p + ".spring", s.spring, ArchShape::kSpringRange));
    s.segments =
        static_cast<int>(r.integer(p + ".segments", s.segments, ArchShape::kSegmentsRange));
    if (s.span >= s.width) r.fail(p + ".span", "must be less than the arch's width");
    if (s.spring + 0.5f * s.span >= s.height)
      r.fail(p + ".spring", "spring + span/2 must be below the arch's height");
    return s;
  }
  if (type == "stairs") {
    StairsShape s;
    s.steps = static_cast<int>(r.integer(p + ".steps", s.steps, StairsShape::kStepsRange));
    s.width = real(r, p + ".width", s.width, StairsShape::kWidthRange);
    s.rise = real(r, p + ".rise", s.rise, StairsShape::kRiseRange);
    s.run = real(r, p + ".run", s.run, StairsShape::kRunRange);
    return s;
  }
  MeshFile m;
  const std::string file = r.string(p + ".file", std::nullopt);
  if (file.empty()) r.fail(p + ".file", "must not be empty");
  const std::filesystem::path path(file);
  m.path = (path.is_absolute() ? path : baseDir / path).lexically_normal().string();
  return m;
}

AoSettings readAo(ConfigReader& r) {
  AoSettings a;
  a.method = r.choice("ao.method", a.method, kAoMethods);
  a.transfer = r.choice("ao.transfer", a.transfer, kAoTransfers);
  a.radius = static_cast<float>(r.real("ao.radius", a.radius, AoSettings::kRadiusRange));
  a.samples = static_cast<int>(r.integer("ao.samples", a.samples, AoSettings::kSamplesRange));
  a.steps = static_cast<int>(r.integer("ao.steps", a.steps, AoSettings::kStepsRange));
  a.falloffExponent = static_cast<float>(
      r.real("ao.falloff_exponent", a.falloffExponent, AoSettings::kFalloffExponentRange));
  a.interleave =
      static_cast<int>(r.integer("ao.interleave", a.interleave, AoSettings::kInterleaveRange));
  a.blurRadius = static_cast<int>(r.integer("ao.blur", a.blurRadius, AoSettings::kBlurRadiusRange));
  a.maxScreenFraction = static_cast<float>(
      r.real("ao.max_screen_radius", a.maxScreenFraction, AoSettings::kMaxScreenFractionRange));
  a.bias = static_cast<float>(r.real("ao.bias", a.bias, AoSettings::kBiasRange));
  a.secondLayer = r.boolean("ao.second_layer", a.secondLayer);
  return a;
}

FogSettings readFog(ConfigReader& r) {
  FogSettings f;
  f.enabled = r.boolean("fog.enabled", f.enabled);
  f.scattering = r.scalarOrVec3("fog.scattering", f.scattering, FogSettings::kScatteringRange);
  f.absorption = r.scalarOrVec3("fog.absorption", f.absorption, FogSettings::kAbsorptionRange);
  f.g = static_cast<float>(r.real("fog.g", f.g, FogSettings::kGRange));
  f.maxDistance =
      static_cast<float>(r.real("fog.max_distance", f.maxDistance, FogSettings::kMaxDistanceRange));
  f.steps = static_cast<int>(r.integer("fog.steps", f.steps, FogSettings::kStepsRange));
  f.interleave =
      static_cast<int>(r.integer("fog.interleave", f.interleave, FogSettings::kInterleaveRange));
  f.gather = r.boolean("fog.gather", f.gather);
  return f;
}

VolumeSettings readVolume(ConfigReader& r, const std::filesystem::path& baseDir) {
  VolumeSettings v;
  v.source = r.choice("volume.type", v.source, kVolumeSources);
  // Every key is read (and checked) whatever the type, so that `--set volume.type="none"` turns a
  // configured volume off without making its other keys unknown.
  if (v.source == VolumeSource::kFile || r.has("volume.file")) {
    const std::string file = r.string("volume.file", std::nullopt);
    if (file.empty()) r.fail("volume.file", "must not be empty");
    const std::filesystem::path path(file);
    v.file = (path.is_absolute() ? path : baseDir / path).lexically_normal().string();
  }
  v.grid = r.string("volume.grid", v.grid);
  if (v.grid.empty()) r.fail("volume.grid", "must not be empty");
  v.lo = r.vec3("volume.min", v.lo, VolumeSettings::kBoxRange);
  v.hi = r.vec3("volume.max", v.hi, VolumeSettings::kBoxRange);
  for (int a = 0; a < 3; ++a)
    if (!(v.hi[a] > v.lo[a])) r.fail("volume.max", "must exceed volume.min on every axis");
  const glm::vec3 extent = v.hi - v.lo;
  const float longest = std::max({extent.x, extent.y, extent.z});
  v.voxelSize = static_cast<float>(
      r.real("volume.voxel_size", longest / 64.0f, Range{longest / 8192.0, longest, true}));
  v.density =
      static_cast<float>(r.real("volume.density", v.density, VolumeSettings::kDensityRange));
  v.extinction = static_cast<float>(
      r.real("volume.extinction", v.extinction, VolumeSettings::kExtinctionRange));
  v.albedo = r.scalarOrVec3("volume.albedo", v.albedo, VolumeSettings::kAlbedoRange);
  v.g = static_cast<float>(r.real("volume.g", v.g, VolumeSettings::kGRange));
  v.emission = r.scalarOrVec3("volume.emission", v.emission, VolumeSettings::kEmissionRange);
  v.sampler = r.choice("volume.sampler", v.sampler, kFreePathSamplers);
  v.step = static_cast<float>(r.real("volume.step", v.step, VolumeSettings::kStepRange));
  v.cellVoxels = static_cast<int>(
      r.integer("volume.majorant_cell", v.cellVoxels, VolumeSettings::kCellVoxelsRange));
  v.runs = r.choice("volume.majorant_runs", v.runs, kMajorantRunModes);
  v.transmittance = r.choice("volume.transmittance", v.transmittance, kTransmittanceEstimators);
  v.shadowTransmittance =
      r.choice("volume.shadow_transmittance", v.shadowTransmittance, kTransmittanceEstimators);
  v.forcedCollision = r.boolean("volume.forced_collision", v.forcedCollision);
  v.transmittanceEvery =
      static_cast<int>(r.integer("volume.transmittance_every", v.transmittanceEvery,
                                 VolumeSettings::kTransmittanceEveryRange));
  v.controlCellVoxels = static_cast<int>(
      r.integer("volume.control_cell", v.controlCellVoxels, VolumeSettings::kCellVoxelsRange));
  v.residualRate = static_cast<float>(
      r.real("volume.residual_rate", v.residualRate, VolumeSettings::kResidualRateRange));
  v.samples =
      static_cast<int>(r.integer("volume.samples", v.samples, VolumeSettings::kSamplesRange));
  v.bounces =
      static_cast<int>(r.integer("volume.bounces", v.bounces, VolumeSettings::kBouncesRange));
  v.brickScattering = r.choice("volume.brick_scattering", v.brickScattering, kBrickScatterings);
  v.brickDeposits = r.choice("volume.brick_deposits", v.brickDeposits, kBrickDepositModes);
  v.seed = static_cast<int>(r.integer("volume.seed", v.seed, VolumeSettings::kSeedRange));
  v.lightMapSize = static_cast<int>(
      r.integer("volume.light_map", v.lightMapSize, VolumeSettings::kLightMapSizeRange));
  v.lightMapSlices = static_cast<int>(
      r.integer("volume.light_map_slices", v.lightMapSlices, VolumeSettings::kLightMapSlicesRange));
  return v;
}

}  // namespace

Config parseConfig(const std::string& text, const std::string& file,
                   const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError::at(file, static_cast<int>(e.source().begin.line),
                         static_cast<int>(e.source().begin.column), "",
                         "TOML syntax error: " + std::string(e.description()));
  }
  for (const std::string& assignment : overrides) applyOverride(root, assignment);

  ConfigReader r(root, file);
  Config c;
  c.file = file;
  c.image = readImage(r);
  c.camera = readCamera(r);
  c.sequence = readSequence(r, c.camera);
  c.sun = readSun(r);
  c.skyRadiance = r.vec3("sky.color", c.skyRadiance, Config::kSkyRadianceRange);
  c.tonemap.exposure = static_cast<float>(
      r.real("tonemap.exposure", c.tonemap.exposure, TonemapSettings::kExposureRange));
  c.tonemap.key =
      static_cast<float>(r.real("tonemap.key", c.tonemap.key, TonemapSettings::kKeyRange));
  c.tonemap.white =
      static_cast<float>(r.real("tonemap.white", c.tonemap.white, TonemapSettings::kWhiteRange));
  c.bloom.enabled = r.boolean("bloom.enabled", c.bloom.enabled);
  c.bloom.threshold = static_cast<float>(
      r.real("bloom.threshold", c.bloom.threshold, BloomSettings::kThresholdRange));
  c.bloom.intensity = static_cast<float>(
      r.real("bloom.intensity", c.bloom.intensity, BloomSettings::kIntensityRange));
  c.bloom.sigma =
      static_cast<float>(r.real("bloom.sigma", c.bloom.sigma, BloomSettings::kSigmaRange));
  c.bloom.method = r.choice("bloom.method", c.bloom.method, kFilterMethods);
  c.bloom.taps = static_cast<int>(r.integer("bloom.taps", c.bloom.taps, BloomSettings::kTapsRange));
  c.dof.enabled = r.boolean("dof.enabled", c.dof.enabled);
  c.dof.focusDistance = static_cast<float>(
      r.real("dof.focus_distance", c.dof.focusDistance, DofSettings::kFocusDistanceRange));
  c.dof.aperture =
      static_cast<float>(r.real("dof.aperture", c.dof.aperture, DofSettings::kApertureRange));
  c.dof.maxRadius =
      static_cast<float>(r.real("dof.max_radius", c.dof.maxRadius, DofSettings::kMaxRadiusRange));
  // The gather has no linear variant: a subset of the filter methods.
  c.dof.method = kFilterMethods.parse(
      r.string("dof.method", kFilterMethods.name(c.dof.method), {"importance", "full"}));
  c.dof.taps = static_cast<int>(r.integer("dof.taps", c.dof.taps, DofSettings::kTapsRange));
  c.render.mode = r.choice("render.mode", c.render.mode, kRenderModes);
  c.render.brickBalance = r.choice("render.brick_balance", c.render.brickBalance, kBrickBalances);
  c.compositor.strategy =
      r.choice("compositor.strategy", c.compositor.strategy, compositor::kStrategies);
  for (std::int64_t k : r.integers("compositor.radix_factors", {},
                                   compositor::CompositeSettings::kRadixFactorsRange))
    c.compositor.radixFactors.push_back(static_cast<int>(k));
  c.compositor.compress = r.boolean("compositor.compress", c.compositor.compress);
  c.compositor.sharedMemory = r.boolean("compositor.shared_memory", c.compositor.sharedMemory);
  compositor::CostModel& model = c.compositor.model;
  model.latency = r.real("compositor.latency", model.latency, compositor::CostModel::kLatencyRange);
  model.bandwidth =
      r.real("compositor.bandwidth", model.bandwidth, compositor::CostModel::kBandwidthRange);
  model.compute = r.real("compositor.compute", model.compute, compositor::CostModel::kComputeRange);
  model.smallBandwidth = r.real("compositor.small_bandwidth", model.smallBandwidth,
                                compositor::CostModel::kSmallBandwidthRange);
  model.smallMessage = r.real("compositor.small_message", model.smallMessage,
                              compositor::CostModel::kSmallMessageRange);
  for (std::int64_t n : r.integers("compositor.torus", {}, compositor::CostModel::kTorusRange))
    model.torus.push_back(static_cast<int>(n));
  model.ranksPerNode = static_cast<int>(r.integer("compositor.ranks_per_node", model.ranksPerNode,
                                                  compositor::CostModel::kRanksPerNodeRange));
  model.loopbackBandwidth = r.real("compositor.loopback_bandwidth", model.loopbackBandwidth,
                                   compositor::CostModel::kLoopbackBandwidthRange);
  for (std::int64_t n : r.integers("compositor.fat_tree", {}, compositor::CostModel::kFatTreeRange))
    model.fatTree.push_back(static_cast<int>(n));
  c.ao = readAo(r);
  c.fog = readFog(r);

  const std::filesystem::path baseDir = file == kDefaultConfigName
                                            ? std::filesystem::current_path()
                                            : std::filesystem::absolute(file).parent_path();
  c.volume = readVolume(r, baseDir);
  const std::size_t count = r.tableCount("object");
  for (std::size_t i = 0; i < count; ++i) {
    const std::string p = "object[" + std::to_string(i) + "]";
    ObjectSettings o;
    o.where = r.location(p) + ": " + p;
    const std::string type =
        r.string(p + ".type", std::nullopt,
                 {"box", "plane", "sphere", "cylinder", "arch", "stairs", "mesh"});
    o.shape = readShape(r, p, type, baseDir);
    o.albedo = r.vec3(p + ".albedo", o.albedo, ObjectSettings::kAlbedoRange);
    o.transform = readTransform(r, p);
    c.objects.push_back(std::move(o));
  }
  r.rejectUnknownKeys();
  c.resolved = r.resolved();
  return c;
}

std::string defaultConfigText() {
  for (const EmbeddedFile& f : embeddedConfigs())
    if (f.path == "default.toml") return std::string(f.text);
  throw InternalError("configs/default.toml is not embedded");
}

}  // namespace cl
