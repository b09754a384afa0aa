// The settings schema: every key the config resolves is documented in configs/README.md, and
// every documented key is one the config reads; every enum table round-trips its names.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "compositor/composite_settings.hpp"
#include "node/config/config.hpp"

namespace cl {
namespace {

// The documented keys: a heading names its table (`[image]`, `[[object]]`,
// `[[sequence.keyframe]]`), and each row of a key table under it, "| `key` | …", one key of it; a
// dotted key in a row is a full path (the post-processing tables share one heading).
std::set<std::string> documentedKeys() {
  std::ifstream in(std::string(CLUSTERLIGHT_SOURCE_DIR) + "/configs/README.md");
  EXPECT_TRUE(in) << "configs/README.md";
  const std::regex heading(R"re(^#{2,3} `\[\[?([a-z_.]+)\]\]?`)re");
  // A row's first cell: one key, or several ("`min`, `max`").
  const std::regex row(R"re(^\| (`[a-z_.]+`(, `[a-z_.]+`)*) \|)re");
  const std::regex key(R"re(`([a-z_.]+)`)re");
  std::set<std::string> keys;
  std::string table, line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (line.rfind("## ", 0) == 0 || line.rfind("### ", 0) == 0)
      table = std::regex_search(line, m, heading) ? std::string(m[1]) : std::string();
    else if (!table.empty() && std::regex_search(line, m, row)) {
      const std::string cell = m[1];
      for (std::sregex_iterator k(cell.begin(), cell.end(), key), end; k != end; ++k) {
        const std::string name = (*k)[1];
        keys.insert(name.find('.') != std::string::npos ? name : table + "." + name);
      }
    }
  }
  return keys;
}

// The resolved config's keys as dotted paths; arrays of tables (objects, keyframes) give their
// members' keys once, without the index.
void flatten(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (j.is_array() && !j.empty() && j.front().is_object()) {
    for (const auto& element : j) flatten(element, prefix, out);
  } else {
    out.insert(prefix);
  }
}

std::set<std::string> resolvedKeys(const std::string& text) {
  std::set<std::string> keys;
  flatten(parseConfig(text, "schema.toml").resolved, "", keys);
  return keys;
}

// Every object type, keyframes and a volume file: every key the reader knows appears.
const char* kEveryKey = R"(
[sequence]
frames = 3
path = "keyframes"
[[sequence.keyframe]]
frame = 0
[[sequence.keyframe]]
frame = 2
position = [1, 2, 9]
fov_y = 40
[volume]
type = "file"
file = "cloud.vdb"
[[object]]
type = "box"
[[object]]
type = "plane"
[[object]]
type = "sphere"
[[object]]
type = "cylinder"
[[object]]
type = "arch"
[[object]]
type = "stairs"
[[object]]
type = "mesh"
file = "mesh.obj"
)";

TEST(ConfigSchema, EveryResolvedKeyIsDocumentedAndEveryDocumentedKeyExists) {
  const std::set<std::string> documented = documentedKeys();
  ASSERT_GT(documented.size(), 50u);
  std::set<std::string> resolved = resolvedKeys(kEveryKey);
  for (const std::string& k : resolvedKeys(defaultConfigText())) resolved.insert(k);
  for (const std::string& k : resolved)
    EXPECT_TRUE(documented.count(k)) << k << " is read by the config but not in configs/README.md";
  for (const std::string& k : documented)
    EXPECT_TRUE(resolved.count(k)) << k << " is in configs/README.md but not read by the config";
}

template <class E, std::size_t N>
void expectRoundTrip(const EnumTable<E, N>& table) {
  std::set<std::string> names;
  for (const auto& e : table.entries()) {
    EXPECT_EQ(table.name(e.value), e.name);
    EXPECT_EQ(table.parse(e.name), e.value);
    EXPECT_TRUE(names.insert(std::string(e.name)).second) << "duplicate name " << e.name;
  }
  // A typo is bad input that lists the choices.
  try {
    (void)table.parse("no-such-name");
    ADD_FAILURE() << table.what() << " parsed an unknown name";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(table.quotedList()), std::string::npos) << e.what();
  }
}

TEST(ConfigSchema, EveryEnumTableRoundTripsItsNames) {
  expectRoundTrip(kAoMethods);
  expectRoundTrip(kAoTransfers);
  expectRoundTrip(kFilterMethods);
  expectRoundTrip(kVolumeSources);
  expectRoundTrip(kFreePathSamplers);
  expectRoundTrip(kMajorantRunModes);
  expectRoundTrip(kCameraPaths);
  expectRoundTrip(kWriteBehindModes);
  expectRoundTrip(kRenderModes);
  expectRoundTrip(compositor::kStrategies);
}

// Parses `key` = each name of `table` and reads the setting back with `get`.
template <class E, std::size_t N, class Get>
void expectEveryNameParses(const EnumTable<E, N>& table, const std::string& key, Get get) {
  for (const auto& e : table.entries())
    EXPECT_EQ(get(parseConfig("", "s.toml", {key + "=\"" + std::string(e.name) + "\""})), e.value)
        << key << " = " << e.name;
}

// The parser's choices are the table's: every name of a table is accepted for its key.
TEST(ConfigSchema, TheParserAcceptsEveryNameOfItsTables) {
  expectEveryNameParses(kAoMethods, "ao.method", [](const Config& c) { return c.ao.method; });
  expectEveryNameParses(kFreePathSamplers, "volume.sampler",
                        [](const Config& c) { return c.volume.sampler; });
  expectEveryNameParses(compositor::kStrategies, "compositor.strategy",
                        [](const Config& c) { return c.compositor.strategy; });
  expectEveryNameParses(kRenderModes, "render.mode", [](const Config& c) { return c.render.mode; });
}

}  // namespace
}  // namespace cl
