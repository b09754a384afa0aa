// Config parsing: the default scene, every error lane of bad input, and --set overrides.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>

#include "compositor/strategy.hpp"
#include "core/errors.hpp"
#include "node/config/config.hpp"

namespace cl {
namespace {

// The message of the InputError that parsing throws ("" if it does not throw).
std::string errorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    (void)parseConfig(text, "scene.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, EmbeddedDefaultParsesWithObjects) {
  const Config c = parseConfig(defaultConfigText(), kDefaultConfigName);
  EXPECT_EQ(c.image.width, 800);
  EXPECT_EQ(c.image.height, 450);
  EXPECT_GT(c.objects.size(), 10u);
  EXPECT_NEAR(glm::length(c.sun.direction), 1.0f, 1e-6f);
  // The resolved config holds defaults too (camera.near is not in the file).
  EXPECT_TRUE(c.resolved["camera"].contains("near"));
}

TEST(Config, EmptyDocumentGivesDefaults) {
  const Config c = parseConfig("", "empty.toml");
  EXPECT_EQ(c.image.width, 800);
  EXPECT_TRUE(c.objects.empty());
}

TEST(Config, SyntaxErrorNamesFileAndLine) {
  const std::string e = errorOf("[image]\nwidth = 320\nheight = = 2\n");
  EXPECT_NE(e.find("scene.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("syntax"), std::string::npos) << e;
}

TEST(Config, UnknownKeyNamesLineAndKeyPath) {
  const std::string e = errorOf("[image]\nwidth = 320\nwidht = 2\n");
  EXPECT_NE(e.find("scene.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("image.widht: unknown key"), std::string::npos) << e;
}

TEST(Config, UnknownSectionAndObjectKey) {
  EXPECT_NE(errorOf("[imgae]\nwidth = 3\n").find("imgae: unknown key"), std::string::npos);
  const std::string e = errorOf("[[object]]\ntype = \"sphere\"\nradius = 1.0\ncolour = 1\n");
  EXPECT_NE(e.find("object[0].colour: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("scene.toml:4:"), std::string::npos) << e;
}

TEST(Config, WrongTypeNamesKeyAndTypes) {
  const std::string e = errorOf("[image]\nwidth = \"wide\"\n");
  EXPECT_NE(e.find("scene.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("image.width: expected an integer, got a string"), std::string::npos) << e;
  EXPECT_NE(
      errorOf("[camera]\nposition = [1, 2]\n").find("camera.position: expected an array of 3"),
      std::string::npos);
  EXPECT_NE(errorOf("image = 3\n").find("image"), std::string::npos);
}

TEST(Config, OutOfRangeAndNonFinite) {
  EXPECT_NE(errorOf("[image]\nwidth = 0\n").find("image.width: 0 is out of range [1, 32768]"),
            std::string::npos);
  EXPECT_NE(errorOf("[image]\nheight = 100000\n").find("out of range"), std::string::npos);
  EXPECT_NE(errorOf("[camera]\nfov_y = 180.0\n").find("camera.fov_y"), std::string::npos);
  EXPECT_NE(errorOf("[camera]\nfov_y = nan\n").find("camera.fov_y: expected a finite number"),
            std::string::npos);
  EXPECT_NE(
      errorOf("[sun]\ncolor = [1.0, inf, 1.0]\n").find("sun.color: element 1 is not a finite"),
      std::string::npos);
  EXPECT_NE(errorOf("[sun]\ncolor = [1.0, -1.0, 1.0]\n").find("sun.color: element 1"),
            std::string::npos);
}

TEST(Config, GeometricConsistency) {
  EXPECT_NE(errorOf("[camera]\nposition = [0, 1, 0]\nlook_at = [0, 1, 0]\n").find("camera.look_at"),
            std::string::npos);
  EXPECT_NE(errorOf("[camera]\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\n")
                .find("camera.up: must not be parallel"),
            std::string::npos);
  EXPECT_NE(errorOf("[sun]\ndirection = [0, 0, 0]\n").find("sun.direction: must not be zero"),
            std::string::npos);
  EXPECT_NE(errorOf("[camera]\nnear = 2.0\nfar = 1.0\n").find("camera.far"), std::string::npos);
  EXPECT_NE(
      errorOf("[[object]]\ntype = \"arch\"\nwidth = 2.0\nspan = 2.5\n").find("object[0].span"),
      std::string::npos);
}

TEST(Config, ObjectsNeedAKnownType) {
  EXPECT_NE(errorOf("[[object]]\nradius = 1.0\n").find("object[0].type: missing required key"),
            std::string::npos);
  EXPECT_NE(errorOf("[[object]]\ntype = \"teapot\"\n").find("'teapot' is not one of"),
            std::string::npos);
  EXPECT_NE(errorOf("[[object]]\ntype = \"mesh\"\n").find("object[0].file: missing required key"),
            std::string::npos);
  EXPECT_NE(errorOf("object = 5\n").find("expected an array of tables"), std::string::npos);
}

TEST(Config, KeysOfOtherShapesAreUnknown) {
  // A sphere has no `size`: reading only the keys of the object's own type catches typos.
  EXPECT_NE(errorOf("[[object]]\ntype = \"sphere\"\nsize = [1, 1, 1]\n")
                .find("object[0].size: unknown key"),
            std::string::npos);
}

TEST(Config, ScaleTakesANumberOrThree) {
  const Config c = parseConfig(
      "[[object]]\ntype = \"box\"\nscale = 2.0\n[[object]]\ntype = "
      "\"box\"\nscale = [1, 2, 3]\n",
      "s.toml");
  EXPECT_EQ(c.objects[0].transform.scale, glm::vec3(2.0f));
  EXPECT_EQ(c.objects[1].transform.scale, glm::vec3(1, 2, 3));
  EXPECT_NE(errorOf("[[object]]\ntype = \"box\"\nscale = 0\n").find("object[0].scale"),
            std::string::npos);
}

TEST(Config, OverridesReplaceAndAdd) {
  const Config c = parseConfig("[image]\nwidth = 320\n[[object]]\ntype = \"sphere\"\n", "s.toml",
                               {"image.width=64", "image.height=48", "camera.fov_y=30",
                                "object[0].albedo=[1, 0, 0]", "sky.color = [0, 0, 0]"});
  EXPECT_EQ(c.image.width, 64);
  EXPECT_EQ(c.image.height, 48);
  EXPECT_FLOAT_EQ(c.camera.fovYDegrees, 30.0f);
  EXPECT_EQ(c.objects[0].albedo, glm::vec3(1, 0, 0));
  EXPECT_EQ(c.resolved["image"]["width"], 64);
}

TEST(Config, BadOverridesNameTheOption) {
  EXPECT_NE(errorOf("", {"image.width=abc"}).find("--set image.width=abc"), std::string::npos);
  EXPECT_NE(errorOf("", {"image.width=abc"}).find("expected an integer, got a string"),
            std::string::npos);
  EXPECT_NE(errorOf("", {"image.width"}).find("expected key=value"), std::string::npos);
  EXPECT_NE(errorOf("", {"object[3].albedo=[1,1,1]"}).find("object[3] does not exist"),
            std::string::npos);
  EXPECT_NE(errorOf("", {"camera.position=[1, 2"}).find("invalid TOML value"), std::string::npos);
  EXPECT_NE(errorOf("", {"image.depth=3"}).find("image.depth: unknown key"), std::string::npos);
  // An index past 2^64 was a std::out_of_range, not an InputError (tests/fuzz/config_fuzz).
  EXPECT_NE(errorOf("", {"object[99999999999999999999].radius=1"}).find("invalid key path"),
            std::string::npos);
}

TEST(Config, MeshPathsAreRelativeToTheConfigFile) {
  const Config c = parseConfig("[[object]]\ntype = \"mesh\"\nfile = \"meshes/bunny.obj\"\n",
                               "/data/scenes/a.toml");
  ASSERT_TRUE(std::holds_alternative<MeshFile>(c.objects[0].shape));
  EXPECT_EQ(std::get<MeshFile>(c.objects[0].shape).path, "/data/scenes/meshes/bunny.obj");
  EXPECT_NE(c.objects[0].where.find("/data/scenes/a.toml:1:1: object[0]"), std::string::npos)
      << c.objects[0].where;
}

TEST(Config, ModeIsValidated) {
  EXPECT_NE(errorOf("", {"render.mode=slices"})
                .find("render.mode: 'slices' is not one of 'tiles', 'bricks'"),
            std::string::npos);
  const Config c = parseConfig(
      "[compositor]\nstrategy = \"radix-k\"\nradix_factors = [2, 4]\ncompress = false\n", "c.toml");
  EXPECT_EQ(c.compositor.strategy, compositor::Strategy::kRadixK);
  EXPECT_EQ(c.compositor.radixFactors, (std::vector<int>{2, 4}));
  EXPECT_FALSE(c.compositor.compress);
  EXPECT_NE(
      errorOf("[compositor]\nradix_factors = [2, 0]\n").find("compositor.radix_factors: element 1"),
      std::string::npos);
}

TEST(Config, CostModelKeys) {
  // The defaults are the development machine's; a cluster's α, β, γ and its torus from the config.
  const Config d = parseConfig("", "d.toml");
  EXPECT_TRUE(d.compositor.model.torus.empty());
  EXPECT_EQ(d.compositor.model.ranksPerNode, 1);
  const Config c = parseConfig(
      "[compositor]\nlatency = 2e-6\nbandwidth = 425e6\ncompute = 2e-9\ntorus = [8, 8, 16]\n"
      "ranks_per_node = 4\nloopback_bandwidth = 3.4e9\nsmall_bandwidth = 4.76e9\n"
      "small_message = 4194304\n",
      "c.toml");
  const compositor::CostModel& m = c.compositor.model;
  EXPECT_DOUBLE_EQ(m.latency, 2e-6);
  EXPECT_DOUBLE_EQ(m.bandwidth, 425e6);
  EXPECT_DOUBLE_EQ(m.compute, 2e-9);
  EXPECT_EQ(m.torus, (std::vector<int>{8, 8, 16}));
  EXPECT_EQ(m.ranksPerNode, 4);
  EXPECT_DOUBLE_EQ(m.loopbackBandwidth, 3.4e9);
  EXPECT_DOUBLE_EQ(m.smallBandwidth, 4.76e9);
  EXPECT_DOUBLE_EQ(m.smallMessage, 4194304);
  EXPECT_DOUBLE_EQ(d.compositor.model.smallBandwidth, 0.0);
  EXPECT_NE(errorOf("[compositor]\nsmall_bandwidth = -1\n").find("compositor.small_bandwidth"),
            std::string::npos);
  EXPECT_NE(errorOf("[compositor]\nbandwidth = 0\n").find("compositor.bandwidth"),
            std::string::npos);
  EXPECT_NE(errorOf("[compositor]\ntorus = [4, 0]\n").find("compositor.torus: element 1"),
            std::string::npos);
  EXPECT_NE(errorOf("[compositor]\nranks_per_node = 0\n").find("compositor.ranks_per_node"),
            std::string::npos);
  EXPECT_NE(errorOf("[compositor]\nlatency = -1\n").find("compositor.latency"), std::string::npos);
  // The torus must hold the ranks: planned for 64 ranks on 2 × 2 × 4 nodes of 4, and refused for
  // 65, naming the key.
  EXPECT_NO_THROW((void)compositor::planComposite(
      64, {compositor::Strategy::kAuto, {}, true, true, {0, 1e9, 0, {2, 2, 4}, 4, 1e9}}, 1 << 20));
  try {
    (void)compositor::planComposite(
        65, {compositor::Strategy::kAuto, {}, true, true, {0, 1e9, 0, {2, 2, 4}, 4, 1e9}}, 1 << 20);
    ADD_FAILURE() << "65 ranks on 64 places";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("compositor.torus: 16 nodes"), std::string::npos)
        << e.what();
  }
  // A fat tree: its shape from the config, and it too must hold the ranks.
  EXPECT_TRUE(d.compositor.model.fatTree.empty());
  EXPECT_EQ(
      parseConfig("[compositor]\nfat_tree = [18, 18, 16]\n", "f.toml").compositor.model.fatTree,
      (std::vector<int>{18, 18, 16}));
  EXPECT_NE(errorOf("[compositor]\nfat_tree = [18, 1]\n").find("compositor.fat_tree: element 1"),
            std::string::npos);
  compositor::CompositeSettings tree;
  tree.model.fatTree = {4, 4};
  EXPECT_NO_THROW((void)compositor::planComposite(16, tree, 1 << 20));
  try {
    (void)compositor::planComposite(17, tree, 1 << 20);
    ADD_FAILURE() << "17 ranks on 16 hosts";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("compositor.fat_tree: 16 hosts"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cl

namespace cl {
namespace {

TEST(Config, AmbientSettingsAndTheirErrors) {
  const Config c = parseConfig(
      "[ao]\nmethod = \"vao-slope\"\ntransfer = \"multibounce\"\nradius = 0.5\nsamples = 8\n"
      "falloff_exponent = 1.0\ninterleave = 2\nblur = 0\nmax_screen_radius = 0.1\nbias = 0.0\n",
      "a.toml");
  EXPECT_EQ(c.ao.method, AoMethod::kVaoSlope);
  EXPECT_EQ(c.ao.transfer, AoTransfer::kMultibounce);
  EXPECT_FLOAT_EQ(c.ao.radius, 0.5f);
  EXPECT_EQ(c.ao.samples, 8);
  EXPECT_EQ(c.ao.interleave, 2);
  EXPECT_EQ(c.ao.blurRadius, 0);
  EXPECT_EQ(c.ao.halo(450), 46);  // 0.1 · 450 + 1 texel, no blur
  // R ≤ 0, N = 0, an unknown method or transfer: config errors that name the key.
  EXPECT_NE(errorOf("[ao]\nradius = 0.0\n").find("scene.toml:2:10: ao.radius"), std::string::npos)
      << errorOf("[ao]\nradius = 0.0\n");
  EXPECT_NE(errorOf("[ao]\nradius = -1.0\n").find("ao.radius"), std::string::npos);
  EXPECT_NE(errorOf("[ao]\nsamples = 0\n").find("scene.toml:2:11: ao.samples"), std::string::npos)
      << errorOf("[ao]\nsamples = 0\n");
  EXPECT_NE(errorOf("", {"ao.method=\"hbao\""}).find("ao.method: 'hbao' is not one of"),
            std::string::npos)
      << errorOf("", {"ao.method=\"hbao\""});
  EXPECT_NE(errorOf("[ao]\ntransfer = \"bent\"\n").find("ao.transfer"), std::string::npos);
  EXPECT_NE(errorOf("[ao]\nfalloff_exponent = 0\n").find("ao.falloff_exponent"), std::string::npos);
  EXPECT_NE(errorOf("[ao]\ninterleave = 9\n").find("ao.interleave"), std::string::npos);
  EXPECT_NE(errorOf("[ao]\nradius = nan\n").find("ao.radius"), std::string::npos);
  EXPECT_NE(errorOf("[ao]\nradios = 1.0\n").find("ao.radios"), std::string::npos);
}

}  // namespace
}  // namespace cl

namespace cl {
namespace {

TEST(Config, FogBloomAndTonemapSettingsAndTheirErrors) {
  const Config c = parseConfig(
      "[fog]\nenabled = true\nscattering = [0.1, 0.2, 0.3]\nabsorption = 0.0\ng = -0.5\n"
      "steps = 8\ninterleave = 4\ngather = false\n[bloom]\nenabled = true\nsigma = 32\n"
      "method = \"linear\"\n[tonemap]\nkey = 0.5\nwhite = 8\n",
      "f.toml");
  EXPECT_TRUE(c.fog.enabled);
  EXPECT_FLOAT_EQ(c.fog.scattering.z, 0.3f);
  EXPECT_FLOAT_EQ(c.fog.g, -0.5f);
  EXPECT_EQ(c.fog.gatherRadius(), 0);  // gather off
  EXPECT_EQ(c.bloom.method, FilterMethod::kLinear);
  EXPECT_FLOAT_EQ(c.tonemap.key, 0.5f);
  EXPECT_NE(errorOf("[fog]\nsteps = 0\n").find("fog.steps"), std::string::npos);
  EXPECT_NE(errorOf("[fog]\ng = 1.0\n").find("fog.g"), std::string::npos);
  EXPECT_NE(errorOf("[fog]\nscattering = -1\n").find("fog.scattering"), std::string::npos);
  EXPECT_NE(errorOf("[fog]\nmax_distance = 0\n").find("fog.max_distance"), std::string::npos);
  EXPECT_NE(errorOf("[bloom]\nsigma = 0\n").find("bloom.sigma"), std::string::npos);
  EXPECT_NE(errorOf("[bloom]\nmethod = \"box\"\n").find("bloom.method: 'box' is not one of"),
            std::string::npos);
  EXPECT_NE(errorOf("[tonemap]\nkey = 0\n").find("tonemap.key"), std::string::npos);
  EXPECT_NE(errorOf("[tonemap]\nwhite = inf\n").find("tonemap.white"), std::string::npos);
}

TEST(Config, VolumeSettingsAndTheirErrors) {
  const Config c = parseConfig(
      "[volume]\ntype = \"cloud\"\nmin = [0, 0, 0]\nmax = [2, 1, 1]\ndensity = 3\n"
      "albedo = [0.9, 0.8, 0.7]\ng = -0.2\nsampler = \"woodcock\"\nsamples = 8\nbounces = 1\n",
      "v.toml");
  EXPECT_TRUE(c.volume.enabled());
  EXPECT_EQ(c.volume.source, VolumeSource::kCloud);
  EXPECT_EQ(c.volume.sampler, FreePathSampler::kWoodcock);
  EXPECT_FLOAT_EQ(c.volume.voxelSize, 2.0f / 64.0f);  // longest side / 64
  EXPECT_FLOAT_EQ(c.volume.albedo.z, 0.7f);
  EXPECT_EQ(c.volume.bounces, 1);
  EXPECT_EQ(c.volume.runs, MajorantRunMode::kAuto);
  EXPECT_EQ(
      parseConfig("[volume]\ntype = \"box\"\nmajorant_runs = \"off\"\n", "v.toml").volume.runs,
      MajorantRunMode::kOff);
  EXPECT_EQ(c.volume.transmittance, TransmittanceEstimator::kUnbiasedRaymarch);  // the default
  const Config t = parseConfig(
      "[volume]\ntype = \"box\"\ntransmittance = \"residual\"\ncontrol_cell = 2\n"
      "residual_rate = 4\n",
      "v.toml");
  EXPECT_EQ(t.volume.transmittance, TransmittanceEstimator::kResidual);
  EXPECT_EQ(t.volume.controlCellVoxels, 2);
  EXPECT_FLOAT_EQ(t.volume.residualRate, 4.0f);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\ntransmittance = \"exact\"\n")
                .find("volume.transmittance: 'exact' is not one of"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\ncontrol_cell = 300\n").find("volume.control_cell"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\nresidual_rate = -1\n").find("volume.residual_rate"),
            std::string::npos);
  // The camera's transmittance at one sample in every n: 16 for unbiased raymarching by default,
  // every sample for the Poisson estimators, a given n for any.
  EXPECT_EQ(c.volume.cameraTransmittanceEvery(), 16);
  EXPECT_EQ(t.volume.cameraTransmittanceEvery(), 1);
  EXPECT_EQ(parseConfig("[volume]\ntype = \"box\"\ntransmittance = \"ratio\"\n"
                        "transmittance_every = 4\n",
                        "v.toml")
                .volume.cameraTransmittanceEvery(),
            4);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\ntransmittance_every = -2\n")
                .find("volume.transmittance_every"),
            std::string::npos);
  // Camera paths' forced collisions: on by default, off by the key, a non-boolean named.
  EXPECT_TRUE(c.volume.forcedCollision);
  EXPECT_FALSE(parseConfig("[volume]\ntype = \"box\"\nforced_collision = false\n", "v.toml")
                   .volume.forcedCollision);
  EXPECT_NE(
      errorOf("[volume]\ntype = \"box\"\nforced_collision = 1\n").find("volume.forced_collision"),
      std::string::npos);
  const Config f =
      parseConfig("[volume]\ntype = \"file\"\nfile = \"media/smoke.vdb\"\n", "/data/scenes/v.toml");
  EXPECT_EQ(f.volume.file, "/data/scenes/media/smoke.vdb");  // relative to the config
  EXPECT_EQ(f.volume.grid, "density");
  EXPECT_FALSE(parseConfig("", "none.toml").volume.enabled());
  // Turned off from the command line, its other keys still known (and checked).
  EXPECT_FALSE(
      parseConfig("[volume]\ntype = \"box\"\ndensity = 2\n", "v.toml", {"volume.type=\"none\""})
          .volume.enabled());
  EXPECT_NE(errorOf("[volume]\ntype = \"fog\"\n").find("volume.type: 'fog' is not one of"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"file\"\n").find("volume.file"), std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\nmin = [0, 0, 0]\nmax = [1, 0, 1]\n")
                .find("volume.max: must exceed volume.min"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\nextinction = -1\n").find("volume.extinction"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\ndensity = nan\n").find("volume.density"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\nsamples = 0\n").find("volume.samples"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\ng = 1\n").find("volume.g"), std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\nmajorant_cell = -1\n").find("volume.majorant_cell"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\nmajorant_runs = \"yes\"\n")
                .find("volume.majorant_runs: 'yes' is not one of"),
            std::string::npos);
  EXPECT_NE(errorOf("[volume]\ntype = \"box\"\ncolour = 1\n").find("volume.colour: unknown key"),
            std::string::npos);
}

}  // namespace
}  // namespace cl
