#pragma once
// Typed, validated reads from a TOML document, addressed by key paths ("camera.position",
// "object[2].radius"). Every read is recorded, so that afterwards
//  - any key the program never asked for is reported as unknown (with file, line and key), and
//  - the resolved configuration (defaults included) can be written to the stats as JSON.
// Errors are InputError with "file:line:column: key: message".
#include <toml++/toml.h>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/enum_table.hpp"
#include "core/range.hpp"

namespace cl {

class ConfigReader {
 public:
  ConfigReader(const toml::table& root, std::string file);

  [[nodiscard]] bool has(std::string_view path) const;
  // Each numeric reader checks the value against a setting's Range (written beside its default in
  // node/settings/) and names it in its message.
  [[nodiscard]] std::int64_t integer(std::string_view path, std::optional<std::int64_t> fallback,
                                     const Range& range);
  // A finite number in the range; integers are accepted.
  [[nodiscard]] double real(std::string_view path, std::optional<double> fallback,
                            const Range& range);
  [[nodiscard]] bool boolean(std::string_view path, std::optional<bool> fallback);
  [[nodiscard]] std::string string(std::string_view path, std::optional<std::string> fallback,
                                   const std::vector<std::string>& choices = {});
  // A string naming one of the table's values; the value named.
  template <class E, std::size_t N>
  [[nodiscard]] E choice(std::string_view path, E fallback, const EnumTable<E, N>& table) {
    return table.parse(string(path, table.name(fallback), table.names()));
  }
  // An array of three finite numbers, each in the range (closed: [lo, hi]).
  [[nodiscard]] glm::vec3 vec3(std::string_view path, std::optional<glm::vec3> fallback,
                               const Range& range);
  // A number (used for all three components) or an array of three numbers, each in the range.
  [[nodiscard]] glm::vec3 scalarOrVec3(std::string_view path, glm::vec3 fallback,
                                       const Range& range);
  // An array of integers, each in the range.
  [[nodiscard]] std::vector<std::int64_t> integers(std::string_view path,
                                                   std::vector<std::int64_t> fallback,
                                                   const Range& range);

  // The number of tables in an array of tables ([[object]]); 0 if the key is absent.
  [[nodiscard]] std::size_t tableCount(std::string_view path);

  // "file:line:column" of the key (or, if absent, of its nearest present parent).
  [[nodiscard]] std::string location(std::string_view path) const;
  // Throws InputError located at the key (or, if absent, at its nearest present parent).
  [[noreturn]] void fail(std::string_view path, std::string_view message) const;
  // Throws InputError for the first key in the document that was never read.
  void rejectUnknownKeys() const;

  [[nodiscard]] const nlohmann::json& resolved() const { return resolved_; }

 private:
  [[nodiscard]] const toml::node* find(std::string_view path) const;
  void markUsed(std::string_view path);
  void record(std::string_view path, nlohmann::json value);
  void checkUnknown(const toml::node& node, const std::string& path) const;

  const toml::table& root_;
  std::string file_;
  std::set<std::string, std::less<>> used_;  // read keys and all their parents
  nlohmann::json resolved_ = nlohmann::json::object();
};

// Applies "--set key=value": the value is TOML ("320", "[1, 0, 0]", "\"text\""); a bare word that
// is not TOML is taken as a string. Key paths may index arrays of tables: "object[2].albedo".
void applyOverride(toml::table& root, std::string_view assignment);

}  // namespace cl
