#include "scenes/textures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vtrb::scenes {
namespace {

/// Mean absolute difference between two columns of an image (all channels).
double ColumnDifference(const robot::RgbImage& image, int a, int b) {
  double sum = 0.0;
  for (int row = 0; row < image.height; ++row) {
    for (int k = 0; k < 3; ++k)
      sum += std::abs(image.Row(row)[3 * a + k] - image.Row(row)[3 * b + k]);
  }
  return sum / (3.0 * image.height);
}

/// Standard deviation of the green channel: a measure of texture.
double GreenSpread(const robot::RgbImage& image) {
  double sum = 0.0;
  double sum2 = 0.0;
  const double n = static_cast<double>(image.width) * image.height;
  for (std::size_t i = 1; i < image.pixels.size(); i += 3) {
    sum += image.pixels[i];
    sum2 += image.pixels[i] * image.pixels[i];
  }
  return std::sqrt(sum2 / n - (sum / n) * (sum / n));
}

TEST(Textures, SameSeedSameBytesOtherSeedOtherBytes) {
  for (TextureKind kind : AllTextureKinds()) {
    const robot::RgbImage a = MakeTexture(kind, 128, 7);
    const robot::RgbImage b = MakeTexture(kind, 128, 7);
    const robot::RgbImage c = MakeTexture(kind, 128, 8);
    EXPECT_EQ(a.pixels, b.pixels) << TextureName(kind);
    EXPECT_NE(a.pixels, c.pixels) << TextureName(kind);
  }
}

TEST(Textures, AreRichAndTileSeamlessly) {
  for (TextureKind kind : AllTextureKinds()) {
    const robot::RgbImage image = MakeTexture(kind, 256, 3);
    // Enough contrast for features (8-bit standard deviation).
    EXPECT_GT(GreenSpread(image), 8.0) << TextureName(kind);
    // The wrap-around seam (last column next to the first) is no harsher than neighbouring columns
    // are on average.
    double inner = 0.0;
    for (int col = 0; col + 1 < image.width; ++col) inner += ColumnDifference(image, col, col + 1);
    inner /= image.width - 1;
    EXPECT_LT(ColumnDifference(image, image.width - 1, 0), 2.5 * inner + 2.0) << TextureName(kind);
  }
}

TEST(Textures, NamesRoundTrip) {
  for (TextureKind kind : AllTextureKinds()) {
    EXPECT_EQ(TextureFromName(TextureName(kind)), kind);
  }
  EXPECT_FALSE(TextureFromName("plaid").has_value());
}

}  // namespace
}  // namespace vtrb::scenes
