#pragma once
// The render settings: every table of the config (configs/README.md documents each key), with its
// defaults. node/config/config.hpp reads and validates them from TOML.
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <variant>
#include <vector>

#include "compositor/composite_settings.hpp"
#include "core/enum_table.hpp"
#include "core/range.hpp"
#include "node/settings/ao_settings.hpp"
#include "node/settings/fog_settings.hpp"
#include "node/settings/post_settings.hpp"
#include "node/settings/volume_settings.hpp"

namespace cl {

// An image at most 32768 pixels a side (a sanity bound; the GL limits are checked at run time).
struct ImageSettings {
  int width = 800;
  static constexpr Range kWidthRange{1, 32768};
  int height = 450;
  static constexpr Range kHeightRange{1, 32768};
};

struct CameraSettings {
  glm::vec3 position{0.0f, 1.6f, 8.0f};
  static constexpr Range kPositionRange{-kUnbounded, kUnbounded};
  glm::vec3 lookAt{0.0f, 1.0f, 0.0f};
  static constexpr Range kLookAtRange{-kUnbounded, kUnbounded};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  static constexpr Range kUpRange{-kUnbounded, kUnbounded};
  float fovYDegrees = 50.0f;
  static constexpr Range kFovYDegreesRange{0, 179, true};
  float nearPlane = 0.05f;
  static constexpr Range kNearPlaneRange{0, kUnbounded, true};
  float farPlane = 500.0f;
  static constexpr Range kFarPlaneRange{0, kUnbounded, true};
};

// A camera path: many frames from one launch (node/scene/camera_path.hpp).
struct Keyframe {
  int frame = 0;
  static constexpr Range kFrameRange{0, 999999};
  glm::vec3 position{0.0f};
  glm::vec3 lookAt{0.0f};
  float fovYDegrees = 50.0f;
};
enum class CameraPath { kOrbit, kKeyframes };
inline constexpr EnumTable<CameraPath, 2> kCameraPaths{
    "camera path", {{{CameraPath::kOrbit, "orbit"}, {CameraPath::kKeyframes, "keyframes"}}}};
// A frame's files written on a thread while the next frame renders: always, never, or where it
// pays (node/app/background_writer.hpp).
enum class WriteBehind { kAuto, kOn, kOff };
inline constexpr EnumTable<WriteBehind, 3> kWriteBehindModes{
    "write-behind mode",
    {{{WriteBehind::kAuto, "auto"}, {WriteBehind::kOn, "on"}, {WriteBehind::kOff, "off"}}}};
struct SequenceSettings {
  int frames = 1;  // 1: a still of [camera]
  static constexpr Range kFramesRange{1, 1000000};
  CameraPath path = CameraPath::kOrbit;
  float orbitDegrees = 360.0f;  // orbit: the turn over all frames, about camera.up through look_at
  static constexpr Range kOrbitDegreesRange{-3600, 3600};
  std::vector<Keyframe> keyframes;  // keyframes: in increasing frame order
  WriteBehind writeBehind = WriteBehind::kAuto;
};

struct SunSettings {
  glm::vec3 direction{0.4f, 0.8f, 0.3f};  // towards the sun, normalised on load
  static constexpr Range kDirectionRange{-kUnbounded, kUnbounded};
  glm::vec3 irradiance{3.0f};  // at normal incidence, per channel
  static constexpr Range kIrradianceRange{0, kUnbounded};
  int shadowMapSize = 2048;
  static constexpr Range kShadowMapSizeRange{16, 32768};
};

// Sort-first tiles of the image, or sort-last kd-tree bricks of the scene.
enum class RenderMode { kTiles, kBricks };
inline constexpr EnumTable<RenderMode, 2> kRenderModes{
    "render mode", {{{RenderMode::kTiles, "tiles"}, {RenderMode::kBricks, "bricks"}}}};
// What brick mode's kd-tree balances where there is a volume: the volume's box alone (each rank
// then holds 1/N of the volume, plus its ghost layer), or the triangles and the volume's box
// half each (node/frame/bricks.hpp).
enum class BrickBalance { kVolume, kMixed };
inline constexpr EnumTable<BrickBalance, 2> kBrickBalances{
    "brick balance", {{{BrickBalance::kVolume, "volume"}, {BrickBalance::kMixed, "mixed"}}}};
struct RenderSettings {
  RenderMode mode = RenderMode::kTiles;
  BrickBalance brickBalance = BrickBalance::kVolume;  // render.brick_balance
};

struct Transform {
  glm::vec3 translate{0.0f};
  static constexpr Range kTranslateRange{-kUnbounded, kUnbounded};
  glm::vec3 rotateDegrees{0.0f};  // about x, then y, then z
  static constexpr Range kRotateDegreesRange{-3600, 3600};
  glm::vec3 scale{1.0f};
  static constexpr Range kScaleRange{0, kUnbounded, true};
};

// Procedural primitives in their local frame (y up), before the transform.
struct BoxShape {
  glm::vec3 size{1.0f};  // centred on the origin
  static constexpr Range kSizeRange{0, kUnbounded};
};
struct PlaneShape {
  float width = 10.0f;  // along x, centred; normal +y
  static constexpr Range kWidthRange{0, kUnbounded, true};
  float depth = 10.0f;  // along z
  static constexpr Range kDepthRange{0, kUnbounded, true};
};
struct SphereShape {
  float radius = 0.5f;
  static constexpr Range kRadiusRange{0, kUnbounded, true};
  int segments = 32;
  static constexpr Range kSegmentsRange{4, 1024};
};
struct CylinderShape {
  float radius = 0.25f;
  static constexpr Range kRadiusRange{0, kUnbounded, true};
  float height = 3.0f;  // from y = 0 up
  static constexpr Range kHeightRange{0, kUnbounded, true};
  int segments = 32;
  static constexpr Range kSegmentsRange{3, 1024};
};
// A wall with a round-headed opening: outer width × height, the opening `span` wide, its
// semicircle springing at height `spring`; `thickness` along z.
struct ArchShape {
  float width = 3.0f;
  static constexpr Range kWidthRange{0, kUnbounded, true};
  float height = 3.5f;
  static constexpr Range kHeightRange{0, kUnbounded, true};
  float thickness = 0.5f;
  static constexpr Range kThicknessRange{0, kUnbounded, true};
  float span = 2.0f;
  static constexpr Range kSpanRange{0, kUnbounded, true};
  float spring = 1.8f;
  static constexpr Range kSpringRange{0, kUnbounded};
  int segments = 24;
  static constexpr Range kSegmentsRange{2, 1024};
};
// `steps` steps rising along +z from y = 0, each `rise` high and `run` deep, `width` along x.
struct StairsShape {
  int steps = 5;
  static constexpr Range kStepsRange{1, 10000};
  float width = 3.0f;
  static constexpr Range kWidthRange{0, kUnbounded, true};
  float rise = 0.18f;
  static constexpr Range kRiseRange{0, kUnbounded, true};
  float run = 0.3f;
  static constexpr Range kRunRange{0, kUnbounded, true};
};
struct MeshFile {
  std::string path;  // resolved against the config file's folder
};

using Shape = std::variant<BoxShape, PlaneShape, SphereShape, CylinderShape, ArchShape, StairsShape,
                           MeshFile>;

struct ObjectSettings {
  std::string where;  // "file:line: object[3]", for messages about this object
  Shape shape;
  glm::vec3 albedo{0.7f};
  static constexpr Range kAlbedoRange{0, 1};
  Transform transform;
};

struct Config {
  std::string file;  // where it came from ("<embedded default.toml>" for the default)
  ImageSettings image;
  CameraSettings camera;
  SequenceSettings sequence;
  SunSettings sun;
  glm::vec3 skyRadiance{0.25f, 0.3f, 0.4f};
  static constexpr Range kSkyRadianceRange{0, kUnbounded};
  TonemapSettings tonemap;
  BloomSettings bloom;
  DofSettings dof;
  RenderSettings render;
  compositor::CompositeSettings compositor;
  AoSettings ao;
  FogSettings fog;
  VolumeSettings volume;
  std::vector<ObjectSettings> objects;
  nlohmann::json resolved;  // every setting with its value, defaults included
};

}  // namespace cl
