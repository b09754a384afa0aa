// The tree's layering, checked from its includes: every folder of the source (tests and benchmarks
// aside) may include only the folders below it in the table, so no include goes up a layer or
// across, and no two folders include each other. Also: <mpi.h> only under mpi/, no GL or EGL
// header under compositor/. Prints every offending include and exits 1; a folder missing from the
// table is an offence too (a new module takes its place in the table deliberately).
//
// usage: layers SOURCE_DIR
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Folder → the folders it may include (besides itself). Bottom to top.
const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::set<std::string> core{"core"};
  static const std::set<std::string> gpuBelow{"core", "node/settings", "node/scene", "node/gl"};
  static const std::map<std::string, std::set<std::string>> table = [] {
    std::map<std::string, std::set<std::string>> t;
    t["core"] = {};
    t["decomp"] = {"core"};
    t["mpi"] = {"core"};
    t["compositor"] = {"core", "decomp", "mpi"};
    t["node/settings"] = {"core", "compositor"};
    t["node/scene"] = {"core", "node/settings"};
    t["node/config"] = {"core", "node/settings", "node/scene"};
    t["node/gl"] = {"core"};
    t["node/gpu"] = gpuBelow;
    t["node/passes"] = {"core",       "decomp",  "compositor", "node/settings",
                        "node/scene", "node/gl", "node/gpu"};
    t["node/render"] = t["node/passes"];
    t["node/render"].insert("node/passes");
    t["node/frame"] = t["node/render"];
    t["node/frame"].insert({"mpi", "node/render"});
    t["node/reference"] = {"core", "compositor", "node/settings", "node/scene"};
    t["node/app"] = t["node/frame"];
    t["node/app"].insert({"node/frame", "node/reference", "node/config"});
    return t;
  }();
  return table;
}

bool isSource(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".cpp" || e == ".hpp" || e == ".h" || e == ".cc";
}

// A cycle among the folders' actual includes (the table forbids them; this also holds the table to
// it): the folders on one, empty if none.
std::vector<std::string> findCycle(const std::set<std::pair<std::string, std::string>>& edges) {
  std::map<std::string, int> state;  // 0 new, 1 on the path, 2 done
  std::vector<std::string> path;
  std::vector<std::string> cycle;
  auto visit = [&](auto&& self, const std::string& v) -> bool {
    state[v] = 1;
    path.push_back(v);
    for (auto it = edges.lower_bound({v, ""}); it != edges.end() && it->first == v; ++it) {
      const std::string& w = it->second;
      if (state[w] == 1) {
        cycle.assign(std::find(path.begin(), path.end(), w), path.end());
        return true;
      }
      if (state[w] == 0 && self(self, w)) return true;
    }
    path.pop_back();
    state[v] = 2;
    return false;
  };
  for (const auto& [from, to] : edges)
    if (state[from] == 0 && visit(visit, from)) break;
  return cycle;
}

std::string folderOf(const std::string& relative) {
  const auto slash = relative.rfind('/');
  return slash == std::string::npos ? std::string() : relative.substr(0, slash);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SOURCE_DIR\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  const std::regex quoted(R"re(^\s*#\s*include\s*"([^"]+)")re");
  const std::regex angled(R"re(^\s*#\s*include\s*<([^>]+)>)re");
  std::vector<std::string> offences;
  std::set<std::pair<std::string, std::string>> edges;
  int files = 0;
  for (const char* top : {"core", "decomp", "mpi", "compositor", "node"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      if (!entry.is_regular_file() || !isSource(entry.path())) continue;
      ++files;
      const std::string rel = fs::relative(entry.path(), root).generic_string();
      const std::string from = folderOf(rel);
      const auto rules = allowed().find(from);
      if (rules == allowed().end()) {
        offences.push_back(rel + ": folder " + from + " has no place in the layer table");
        continue;
      }
      std::ifstream in(entry.path());
      std::string line;
      int number = 0;
      while (std::getline(in, line)) {
        ++number;
        std::smatch m;
        const std::string where = rel + ":" + std::to_string(number) + ": ";
        if (std::regex_search(line, m, angled)) {
          const std::string header = m[1];
          if (header == "mpi.h" && from != "mpi")
            offences.push_back(where + "<mpi.h> outside mpi/");
          const bool gl = header.rfind("epoxy/", 0) == 0 || header.rfind("GL/", 0) == 0 ||
                          header.rfind("EGL/", 0) == 0;
          if (gl && from == "compositor")
            offences.push_back(where + "GL in compositor/: " + header);
          continue;
        }
        if (!std::regex_search(line, m, quoted)) continue;
        const std::string target = m[1];
        if (!fs::exists(root / target)) continue;  // generated in the build folder
        const std::string to = folderOf(target);
        if (to == from) continue;
        edges.insert({from, to});
        if (!rules->second.count(to))
          offences.push_back(where + from + " may not include " + to + " (" + target + ")");
      }
    }
  }
  if (const std::vector<std::string> cycle = findCycle(edges); !cycle.empty()) {
    std::string text = "folder cycle:";
    for (const std::string& f : cycle) text += " " + f + " ->";
    offences.push_back(text + " " + cycle.front());
  }
  for (const std::string& o : offences) std::printf("%s\n", o.c_str());
  std::printf("%d files, %zu folder edges, %zu offences\n", files, edges.size(), offences.size());
  return offences.empty() && files > 0 ? 0 : 1;
}
