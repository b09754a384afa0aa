#pragma once
// The render configuration read from TOML: the settings of node/settings/settings.hpp, validated
// on load (bad input names the file, line and key).
#include <string>
#include <vector>

#include "node/settings/settings.hpp"

namespace cl {

// Parses and validates TOML text. `file` names it in messages and anchors relative mesh paths;
// `overrides` are "key=value" assignments applied before validation (the --set option).
// Throws InputError.
[[nodiscard]] Config parseConfig(const std::string& text, const std::string& file,
                                 const std::vector<std::string>& overrides = {});

// The embedded configs/default.toml.
[[nodiscard]] std::string defaultConfigText();
inline constexpr const char* kDefaultConfigName = "<embedded configs/default.toml>";

}  // namespace cl
