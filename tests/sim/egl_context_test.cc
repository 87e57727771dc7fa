#include "sim/egl_context.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace vtrb::sim {
namespace {

TEST(EglContext, CreatesAHeadlessContextWithoutADisplay) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  const EglContext context;
  EXPECT_TRUE(context.platform() == "device" || context.platform() == "surfaceless");
  EXPECT_FALSE(context.renderer().empty());
  EXPECT_NO_THROW(context.MakeCurrent());
  std::cout << "EGL platform " << context.platform() << ", renderer " << context.renderer() << "\n";
}

TEST(EglContext, TwoContextsCanLiveTogether) {
  ::unsetenv("DISPLAY");
  const EglContext first;
  {
    const EglContext second;
    second.MakeCurrent();
  }
  EXPECT_NO_THROW(first.MakeCurrent());
}

TEST(EglContext, RejectsAnUnknownForcedPlatform) {
  ::setenv("VTRB_EGL_PLATFORM", "wayland", 1);
  EXPECT_THROW(EglContext{}, std::runtime_error);
  ::unsetenv("VTRB_EGL_PLATFORM");
}

}  // namespace
}  // namespace vtrb::sim
