#include "node/gl/shader_source.hpp"

#include <algorithm>
#include <regex>
#include <sstream>

#include "core/embedded_file.hpp"
#include "core/errors.hpp"

namespace cl::gl {

namespace {

std::string_view findShader(std::string_view path) {
  for (const EmbeddedFile& f : embeddedShaders())
    if (f.path == path) return f.text;
  throw InternalError("shader file shaders/" + std::string(path) + " is not embedded");
}

void expand(std::string_view path, ShaderSource& out, std::vector<std::string>& stack, bool top,
            const Defines& defines) {
  if (std::find(stack.begin(), stack.end(), path) != stack.end())
    throw InternalError("shaders/" + std::string(path) + ": #include cycle");
  stack.emplace_back(path);
  const int fileIndex = static_cast<int>(out.files.size());
  out.files.emplace_back(path);
  std::istringstream in{std::string(findShader(path))};
  std::string line;
  int lineNumber = 0;
  bool sawVersion = !top;
  static const std::regex includeRe(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
  while (std::getline(in, line)) {
    ++lineNumber;
    std::smatch m;
    if (top && !sawVersion && line.rfind("#version", 0) == 0) {
      sawVersion = true;
      out.text += line + "\n";
      for (const auto& [name, value] : defines) out.text += "#define " + name + " " + value + "\n";
      out.text +=
          "#line " + std::to_string(lineNumber + 1) + " " + std::to_string(fileIndex) + "\n";
    } else if (std::regex_match(line, m, includeRe)) {
      if (!sawVersion)
        throw InternalError("shaders/" + std::string(path) + ":" + std::to_string(lineNumber) +
                            ": #include before #version");
      out.text += "#line 1 " + std::to_string(out.files.size()) + "\n";
      expand(m[1].str(), out, stack, false, defines);
      out.text +=
          "#line " + std::to_string(lineNumber + 1) + " " + std::to_string(fileIndex) + "\n";
    } else {
      out.text += line + "\n";
    }
  }
  if (!sawVersion)
    throw InternalError("shaders/" + std::string(path) + ": the first line must be #version");
  stack.pop_back();
}

}  // namespace

ShaderSource loadShader(std::string_view path, const Defines& defines) {
  ShaderSource out;
  std::vector<std::string> stack;
  expand(path, out, stack, true, defines);
  return out;
}

std::string annotateShaderLog(std::string_view log, const std::vector<std::string>& files) {
  static const std::regex locationRe(R"(^(?:ERROR: )?(\d+)(?::(\d+)\((\d+)\)|\((\d+)\)\s*):?)");
  std::istringstream in{std::string(log)};
  std::string line, out;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, locationRe)) {
      const std::size_t file = std::stoul(m[1].str());
      const std::string lineNo = m[2].matched ? m[2].str() : m[4].str();
      const std::string name = file < files.size() ? files[file] : "?";
      out += "shaders/" + name + ":" + lineNo + ":" + m.suffix().str() + "\n";
    } else {
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace cl::gl
