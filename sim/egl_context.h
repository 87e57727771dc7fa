#pragma once

#include <memory>
#include <string>

namespace vtrb::sim {

/// A headless OpenGL context through EGL, current on the calling thread while it lives.
///
/// The platform is chosen automatically: first an EGL device that is a real GPU (NVIDIA and other
/// vendors' device platform), then Mesa's surfaceless platform (llvmpipe on CPU-only machines). Set
/// $VTRB_EGL_PLATFORM to "device" or "surfaceless" to force one. No X display is needed.
class EglContext {
 public:
  /// Throws std::runtime_error saying what each platform answered when none gives a context.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes the context current on the calling thread.
  void MakeCurrent() const;
  /// "device" or "surfaceless".
  const std::string& platform() const { return platform_; }
  /// GL_RENDERER of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& renderer() const { return renderer_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string platform_;
  std::string renderer_;
};

}  // namespace vtrb::sim
