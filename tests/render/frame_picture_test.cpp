#include "pls4d/render/frame_picture.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"

namespace pls4d::render {
namespace {

class FramePictureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cloud_.push_back(10.0f, 0.0f, 0.0f, 0.5f);
    cloud_.push_back(12.0f, 3.0f, 0.0f, 0.5f);
    pred_ = {40, 10 | (5u << 16)};
    gt_ = {40, 10 | (6u << 16)};
    options_.bev.extent_m = 20.0;
    options_.bev.resolution_m = 0.1;  // 400 x 400 per view
  }
  // Pixels of `c` in the rows [y0, y1) of `im`.
  static int count(const Image& im, Rgb c, int y0, int y1, int x0 = 0, int x1 = -1) {
    if (x1 < 0) x1 = im.width();
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += im.at(x, y) == c;
    return n;
  }
  LabelConfig config_ = LabelConfig::loadDefault();
  PointCloud cloud_;
  std::vector<std::uint32_t> pred_, gt_;
  FramePictureOptions options_;
};

TEST_F(FramePictureTest, GroundTruthBesideDoublesTheWidth) {
  const Image alone = renderFramePicture(cloud_, pred_, nullptr, config_, options_);
  const Image both = renderFramePicture(cloud_, pred_, &gt_, config_, options_);
  EXPECT_EQ(alone.width(), 400);
  EXPECT_EQ(both.width(), 2 * alone.width());
  EXPECT_GT(alone.height(), 400);  // title and legend besides the view
}

TEST_F(FramePictureTest, EachViewIsTitled) {
  FramePictureOptions o = options_;
  o.legend = false;
  const Image both = renderFramePicture(cloud_, pred_, &gt_, config_, o);
  const int title_h = both.height() - 400;
  ASSERT_GT(title_h, 14);
  const Rgb text{235, 235, 235};
  // Both titles' text, centred in their halves; "ground truth" is the longer one.
  const int left = count(both, text, 0, title_h, 0, 400), right = count(both, text, 0, title_h, 400, 800);
  EXPECT_GT(left, 50);
  EXPECT_GT(right, left);
  // The left title is centred: ink on both sides of the middle of its half.
  EXPECT_GT(count(both, text, 0, title_h, 100, 200), 0);
  EXPECT_GT(count(both, text, 0, title_h, 200, 300), 0);
  EXPECT_EQ(count(both, text, 0, title_h, 0, 100), 0);
}

TEST_F(FramePictureTest, CaptionAndLegendAddRows) {
  FramePictureOptions o = options_;
  o.legend = false;
  const int bare = renderFramePicture(cloud_, pred_, nullptr, config_, o).height();
  o.caption = "sequence 00  frame 000000";
  const int captioned = renderFramePicture(cloud_, pred_, nullptr, config_, o).height();
  o.legend = true;
  const int legend = renderFramePicture(cloud_, pred_, nullptr, config_, o).height();
  EXPECT_GT(captioned, bare);
  EXPECT_GT(legend, captioned);
}

TEST_F(FramePictureTest, LegendShowsTheClassColour) {
  FramePictureOptions o = options_;
  o.legend = false;
  const int views_h = renderFramePicture(cloud_, pred_, nullptr, config_, o).height();
  const Image im = renderFramePicture(cloud_, pred_, nullptr, config_, options_);
  EXPECT_GT(count(im, Rgb{255, 0, 255}, views_h, im.height()), 100);  // road's swatch
}

TEST_F(FramePictureTest, MismatchedGroundTruthThrows) {
  const std::vector<std::uint32_t> short_gt{40};
  EXPECT_THROW(renderFramePicture(cloud_, pred_, &short_gt, config_, options_), Error);
  const std::vector<std::uint32_t> short_pred{40};
  EXPECT_THROW(renderFramePicture(cloud_, short_pred, nullptr, config_, options_), Error);
}

}  // namespace
}  // namespace pls4d::render
