#include "sim/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <vector>

namespace vtrb::sim {
namespace {

/// EGL displays are per process and eglTerminate ends every context on one: count the users of each
/// display and terminate it only when the last one goes.
std::mutex display_mutex;
std::map<EGLDisplay, int> display_users;

void AcquireDisplay(EGLDisplay display) {
  std::lock_guard lock(display_mutex);
  ++display_users[display];
}

void ReleaseDisplay(EGLDisplay display) {
  std::lock_guard lock(display_mutex);
  if (--display_users[display] == 0) {
    display_users.erase(display);
    eglTerminate(display);
  }
}

bool HasExtension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = std::strstr(extensions, name); p != nullptr; p = std::strstr(p + 1, name)) {
    const bool starts = p == extensions || p[-1] == ' ';
    const bool ends = p[length] == '\0' || p[length] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error " + std::to_string(error);
  }
}

/// A display with an OpenGL context made current on it, or why not.
struct Attempt {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string failure;
};

/// Initialises `display` and creates a current desktop-GL context on it (no surface: MuJoCo renders
/// into its own framebuffer objects).
Attempt CreateContext(EGLDisplay display) {
  Attempt attempt;
  if (display == EGL_NO_DISPLAY) {
    attempt.failure = "no display";
    return attempt;
  }
  EGLint major = 0;
  EGLint minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
    attempt.failure = "eglInitialize: " + EglErrorName(eglGetError());
    return attempt;
  }
  AcquireDisplay(display);
  const EGLint config_attributes[] = {EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_STENCIL_SIZE,
                                      8,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &count) != EGL_TRUE || count < 1) {
    attempt.failure = "no RGBA8/depth24 OpenGL config";
    ReleaseDisplay(display);
    return attempt;
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    attempt.failure = "eglBindAPI(EGL_OPENGL_API): " + EglErrorName(eglGetError());
    ReleaseDisplay(display);
    return attempt;
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    attempt.failure = "eglCreateContext: " + EglErrorName(eglGetError());
    ReleaseDisplay(display);
    return attempt;
  }
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    attempt.failure = "eglMakeCurrent: " + EglErrorName(eglGetError());
    eglDestroyContext(display, context);
    ReleaseDisplay(display);
    return attempt;
  }
  attempt.display = display;
  attempt.context = context;
  return attempt;
}

/// Tries each EGL device that is not a software renderer.
Attempt TryDevicePlatform() {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client_extensions, "EGL_EXT_platform_device")) {
    return {.failure = "EGL_EXT_platform_device not supported"};
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (query_devices == nullptr || query_device_string == nullptr ||
      get_platform_display == nullptr) {
    return {.failure = "device enumeration functions missing"};
  }
  EGLint count = 0;
  std::vector<EGLDeviceEXT> devices(16);
  if (query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count) != EGL_TRUE) {
    return {.failure = "eglQueryDevicesEXT: " + EglErrorName(eglGetError())};
  }
  std::string failures;
  for (EGLint i = 0; i < count; ++i) {
    // Software devices (Mesa's llvmpipe) are left to the surfaceless platform.
    const char* extensions = query_device_string(devices[i], EGL_EXTENSIONS);
    if (HasExtension(extensions, "EGL_MESA_device_software")) continue;
    Attempt attempt =
        CreateContext(get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr));
    if (attempt.context != EGL_NO_CONTEXT) return attempt;
    failures += " device " + std::to_string(i) + ": " + attempt.failure + ";";
  }
  return {.failure = failures.empty() ? "no hardware EGL device" : failures};
}

/// Mesa's surfaceless platform.
Attempt TrySurfacelessPlatform() {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    return {.failure = "EGL_MESA_platform_surfaceless not supported"};
  }
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) return {.failure = "eglGetPlatformDisplayEXT missing"};
  return CreateContext(
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
}

}  // namespace

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

EglContext::EglContext() : impl_(std::make_unique<Impl>()) {
  // Which platforms to try, in order.
  const char* forced = std::getenv("VTRB_EGL_PLATFORM");
  const std::string choice = forced != nullptr ? forced : "";
  if (!choice.empty() && choice != "device" && choice != "surfaceless") {
    throw std::runtime_error("VTRB_EGL_PLATFORM must be 'device' or 'surfaceless', not '" + choice +
                             "'");
  }

  // Try them; keep what each said.
  std::string report;
  Attempt attempt;
  if (choice.empty() || choice == "device") {
    attempt = TryDevicePlatform();
    if (attempt.context != EGL_NO_CONTEXT)
      platform_ = "device";
    else
      report += "device platform: " + attempt.failure + "; ";
  }
  if (platform_.empty() && (choice.empty() || choice == "surfaceless")) {
    attempt = TrySurfacelessPlatform();
    if (attempt.context != EGL_NO_CONTEXT)
      platform_ = "surfaceless";
    else
      report += "surfaceless platform: " + attempt.failure;
  }
  if (platform_.empty()) {
    throw std::runtime_error(
        "cannot create a headless OpenGL context (" + report +
        "); install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri) or a GPU driver");
  }
  impl_->display = attempt.display;
  impl_->context = attempt.context;
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  renderer_ = renderer != nullptr ? renderer : "unknown";
}

EglContext::~EglContext() {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(impl_->display, impl_->context);
  ReleaseDisplay(impl_->display);
}

void EglContext::MakeCurrent() const {
  if (eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context) != EGL_TRUE) {
    throw std::runtime_error("eglMakeCurrent failed: " + EglErrorName(eglGetError()));
  }
}

}  // namespace vtrb::sim
