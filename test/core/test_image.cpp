#include <gtest/gtest.h>

#include <filesystem>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"

using namespace drs;

namespace {
core::Image gradient(int w, int h) {
  core::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.at(x, y)[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      img.at(x, y)[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      img.at(x, y)[2] = 77;
    }
  return img;
}
}  // namespace

TEST(Image, PngRoundTripIsExactAndKeepsChannelOrder) {
  core::Image img = gradient(16, 8);
  auto path = (std::filesystem::temp_directory_path() / "drs_test_roundtrip.png").string();
  core::savePng(img, path);
  core::Image back = core::loadImage(path);
  ASSERT_EQ(back.width, 16);
  ASSERT_EQ(back.height, 8);
  EXPECT_EQ(back.data, img.data);
  EXPECT_EQ(back.at(15, 0)[0], 255);  // red grows to the right
  EXPECT_EQ(back.at(0, 7)[1], 255);   // green grows downwards
}

TEST(Image, LoadMissingFileNamesThePath) {
  try {
    core::loadImage("/nonexistent/dir/x.png");
    FAIL() << "no throw";
  } catch (const core::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.png"), std::string::npos);
  }
}

TEST(Image, ResizeAveragesAndTileLaysOut) {
  core::Image img(4, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) img.at(x, y)[0] = (x < 2) ? 0 : 200;
  core::Image small = core::resize(img, 2, 2);
  EXPECT_EQ(small.at(0, 0)[0], 0);
  EXPECT_EQ(small.at(1, 1)[0], 200);
  core::Image t = core::tile({img, img, img}, 2, 1);
  EXPECT_EQ(t.width, 2 * 4 + 3);
  EXPECT_EQ(t.height, 2 * 4 + 3);
  EXPECT_EQ(core::upscaleNearest(img, 3).width, 12);
  EXPECT_DOUBLE_EQ(core::meanSquaredError(img, img), 0.0);
  EXPECT_GT(core::meanSquaredError(img, core::Image(4, 4)), 0.0);
  EXPECT_THROW(core::meanSquaredError(img, core::Image(2, 2)), core::InvalidInput);
}

TEST(Image, SameImageToleratesLessThanOneGreyLevelOnAverage) {
  core::Image a(4, 4), b(4, 4);  // 48 bytes
  EXPECT_TRUE(core::sameImage(a, b));
  for (int i = 0; i < 47; ++i) b.data[i] = 1;  // mean difference 47/48: below one grey level
  EXPECT_TRUE(core::sameImage(a, b));
  b.data[47] = 1;  // 48/48: one grey level
  EXPECT_FALSE(core::sameImage(a, b));
  core::Image c(4, 4);
  c.at(2, 2)[0] = 255;  // one bright pixel changed: 255/48
  EXPECT_FALSE(core::sameImage(a, c));
  EXPECT_FALSE(core::sameImage(a, core::Image(2, 2)));
}
