// `pls4d render` on a real SemanticKITTI frame (../shared/data/semantickitti-mini), with the
// ground truth standing in for predictions.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "png_check.hpp"

namespace pls4d::render {
namespace {

namespace fs = std::filesystem;

TEST(RenderRealDataTest, RendersARealFrameBesideItsGroundTruth) {
  PLS4D_REQUIRE_REAL_DATA(root);
  PLS4D_REQUIRE_PNGJS();
  pls4d::testing::TempDir tmp("pls4d-render-real");
  const auto s = kitti::Dataset(root).sequence("07");
  kitti::writePrediction(tmp.path() / "pred", "07", 0, s.labels(0));
  const fs::path out = tmp.path() / "pics";
  const std::string cmd = std::string("'") + PLS4D_CLI_PATH + "' render --dataset '" + root.string() +
                          "' --predictions '" + (tmp.path() / "pred").string() + "' --sequence 07 --frames 0 --out '" +
                          out.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  const auto d = testing::decodeWithPngjs(out / "07" / "000000.png", {{500, 600}});
  ASSERT_TRUE(d);
  EXPECT_EQ(d->width, 2000);  // two 1000-pixel views (+-50 m at 0.1 m)
  EXPECT_GT(d->height, 1000);
}

}  // namespace
}  // namespace pls4d::render
