#include "node/gl/egl_context.hpp"

// epoxy's GL header first, then its EGL header (docs/design.md: never <EGL/egl.h> beside epoxy).
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include "core/errors.hpp"

namespace cl::gl {

namespace {

bool hasExtension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view all(list);
  std::size_t pos = 0;
  while ((pos = all.find(name, pos)) != std::string_view::npos) {
    const bool startOk = pos == 0 || all[pos - 1] == ' ';
    const bool endOk = pos + name.size() == all.size() || all[pos + name.size()] == ' ';
    if (startOk && endOk) return true;
    pos += name.size();
  }
  return false;
}

std::string eglErrorText(const char* call) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%s failed (EGL error 0x%04x)", call, eglGetError());
  return buffer;
}

void GLAPIENTRY debugCallback(GLenum, GLenum type, GLuint id, GLenum severity, GLsizei length,
                              const GLchar* message, const void*) {
  const std::string_view text(message, length > 0 ? length : std::strlen(message));
  if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH)
    spdlog::error("GL debug {}: {}", id, text);
  else if (severity == GL_DEBUG_SEVERITY_MEDIUM)
    spdlog::warn("GL debug {}: {}", id, text);
  else
    spdlog::debug("GL debug {}: {}", id, text);
}

// Creates a 4.5 core context on an initialised display; nullptr on failure.
EGLContext createContext(EGLDisplay display, bool debug) {
  if (!eglBindAPI(EGL_OPENGL_API)) return EGL_NO_CONTEXT;
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!hasExtension(extensions, "EGL_KHR_surfaceless_context")) {
    spdlog::debug("EGL display lacks EGL_KHR_surfaceless_context");
    return EGL_NO_CONTEXT;
  }
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!hasExtension(extensions, "EGL_KHR_no_config_context")) {
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(display, wanted, &config, 1, &count) || count == 0) return EGL_NO_CONTEXT;
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               4,
                               EGL_CONTEXT_MINOR_VERSION,
                               5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_CONTEXT_OPENGL_DEBUG,
                               debug ? EGL_TRUE : EGL_FALSE,
                               EGL_NONE};
  return eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
}

}  // namespace

EglContext::EglContext(const ContextOptions& options) {
  const char* forced = std::getenv("CLUSTERLIGHT_EGL_PLATFORM");
  const std::string_view platform = forced ? forced : "";
  if (!platform.empty() && platform != "device" && platform != "surfaceless")
    throw InputError("CLUSTERLIGHT_EGL_PLATFORM must be 'device' or 'surfaceless', not '" +
                     std::string(platform) + "'");
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::string deviceFailure;

  // 1. The device platform: one code path for GPU nodes and llvmpipe (EGL_MESA_device_software).
  if (platform != "surfaceless" && hasExtension(clientExtensions, "EGL_EXT_platform_device") &&
      hasExtension(clientExtensions, "EGL_EXT_device_enumeration")) {
    EGLint total = 0;
    eglQueryDevicesEXT(0, nullptr, &total);
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(std::max(total, 0)));
    if (total > 0) eglQueryDevicesEXT(total, devices.data(), &total);
    // Prefer hardware devices; the software device is chosen only when it is all there is.
    std::vector<EGLDeviceEXT> hardware;
    for (EGLDeviceEXT d : devices)
      if (!hasExtension(eglQueryDeviceStringEXT(d, EGL_EXTENSIONS), "EGL_MESA_device_software"))
        hardware.push_back(d);
    const std::vector<EGLDeviceEXT>& eligible = hardware.empty() ? devices : hardware;
    if (!eligible.empty()) {
      int index = options.localRank % static_cast<int>(eligible.size());
      if (const char* chosen = std::getenv("CLUSTERLIGHT_EGL_DEVICE")) {
        char* end = nullptr;
        const long value = std::strtol(chosen, &end, 10);
        if (end == chosen || *end != '\0' || value < 0 ||
            value >= static_cast<long>(eligible.size()))
          throw InputError("CLUSTERLIGHT_EGL_DEVICE=" + std::string(chosen) +
                           ": expected a device index in [0, " +
                           std::to_string(eligible.size() - 1) + "]");
        index = static_cast<int>(value);
      }
      EGLDisplay display =
          eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, eligible[index], nullptr);
      EGLint major = 0, minor = 0;
      if (display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor)) {
        EGLContext context = createContext(display, options.debug);
        if (context != EGL_NO_CONTEXT) {
          display_ = display;
          context_ = context;
          info_.platform = "device";
          info_.deviceIndex = index;
          info_.deviceCount = static_cast<int>(eligible.size());
          const char* ext = eglQueryDeviceStringEXT(eligible[index], EGL_EXTENSIONS);
          info_.deviceExtensions = ext ? ext : "";
        } else {
          deviceFailure = eglErrorText("eglCreateContext on the device platform");
          eglTerminate(display);
        }
      } else {
        deviceFailure = eglErrorText("eglInitialize on the device platform");
      }
    } else {
      deviceFailure = "no EGL devices";
    }
  } else if (platform != "surfaceless") {
    deviceFailure = "EGL_EXT_platform_device is not available";
  }
  if (platform == "device" && context_ == nullptr)
    throw EnvironmentError("EGL device platform: " + deviceFailure);

  // 2. Mesa's surfaceless platform.
  if (context_ == nullptr) {
    if (!deviceFailure.empty()) spdlog::warn("{}; falling back to EGL surfaceless", deviceFailure);
    if (!hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless"))
      throw EnvironmentError("no headless EGL platform: " + deviceFailure +
                             ", and EGL_MESA_platform_surfaceless is not available");
    EGLDisplay display =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
      throw InternalError(eglErrorText("eglInitialize on the surfaceless platform"));
    EGLContext context = createContext(display, options.debug);
    if (context == EGL_NO_CONTEXT) {
      const std::string text = eglErrorText("eglCreateContext (OpenGL 4.5 core, surfaceless)");
      eglTerminate(display);
      throw InternalError(text);
    }
    display_ = display;
    context_ = context;
    info_.platform = "surfaceless";
  }

  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    const std::string text = eglErrorText("eglMakeCurrent");
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
    throw InternalError(text);
  }
  info_.vendor = reinterpret_cast<const char*>(glGetString(GL_VENDOR));
  info_.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  info_.version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (epoxy_gl_version() < 45) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
    throw EnvironmentError("OpenGL 4.5 is required; the context has " + info_.version);
  }
  if (options.debug) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debugCallback, nullptr);
  }
}

EglContext::~EglContext() {
  if (display_ == nullptr) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

void EglContext::makeCurrent() const {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw InternalError(eglErrorText("eglMakeCurrent"));
}

}  // namespace cl::gl
