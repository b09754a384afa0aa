#pragma once
// A headless OpenGL 4.5 core context through EGL: the device platform first (the device chosen by
// the node-local rank; CLUSTERLIGHT_EGL_DEVICE=<index> overrides), Mesa's surfaceless platform as
// the fallback (CLUSTERLIGHT_EGL_PLATFORM=surfaceless forces it). No window system anywhere.
#include <string>

namespace cl::gl {

struct ContextOptions {
  int localRank = 0;   // picks the device: localRank mod the number of devices
  bool debug = false;  // a debug context whose messages go to the log
};

struct ContextInfo {
  std::string platform;  // "device" or "surfaceless"
  int deviceIndex = -1;  // on the device platform
  int deviceCount = 0;   // devices eligible for selection (hardware ones when there are any)
  std::string deviceExtensions;
  std::string vendor;
  std::string renderer;
  std::string version;
};

class EglContext {
 public:
  explicit EglContext(const ContextOptions& options);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  [[nodiscard]] const ContextInfo& info() const { return info_; }
  // Makes this context current on the calling thread again (after another one was).
  void makeCurrent() const;

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  ContextInfo info_;
};

}  // namespace cl::gl
