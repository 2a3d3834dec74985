#include "pls4d/pipeline/pipeline_options.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::pipeline {
namespace {

std::string writeConfig(const testing::TempDir& dir, const std::string& body) {
  const auto path = (dir.path() / "pipeline.yaml").string();
  std::ofstream(path) << body;
  return path;
}

std::string shippedBody(const std::string& extra = "", const std::string& backend = "network") {
  const std::string c = defaultConfigDir();
  return "pipeline:\n  labels: " + c + "/semantic-kitti.yaml\n  volume: " + c + "/volume.yaml\n  clustering: " + c +
         "/clustering.yaml\n  tracking: " + c + "/tracking.yaml\n  backend: " + backend +
         "\n  checkpoint: model.pt\n  threads: 2\n  device: cpu\n  class_prior: 0.5\n  class_prior_scope: all\n  test_time_flips: 2\n  upsample: nearest\n" + extra;
}

}  // namespace

TEST(PipelineOptionsTest, ShippedConfigLoadsEveryStage) {
  const auto o = loadDefaultPipelineOptions();
  EXPECT_EQ(o.backend, BackendKind::kNetwork);
  EXPECT_EQ(o.volume.tau, 4);
  EXPECT_EQ(o.volume.strategy, volume::Strategy::kImportance);
  EXPECT_FLOAT_EQ(o.clustering.seed_min_objectness, 0.3f);
  EXPECT_EQ(o.tracking.tracker, tracking::TrackerKind::kAssociation);
  EXPECT_NE(o.checkpoint.find("model/"), std::string::npos);
}

TEST(PipelineOptionsTest, RelativePathsResolveAgainstTheFilesFolder) {
  testing::TempDir dir;
  const auto o = loadPipelineOptions(writeConfig(dir, shippedBody()));
  EXPECT_EQ(o.checkpoint, (dir.path() / "model.pt").string());
}

TEST(PipelineOptionsTest, ClassPriorIsReadAndChecked) {
  testing::TempDir dir;
  const auto o = loadPipelineOptions(writeConfig(dir, shippedBody()));
  EXPECT_DOUBLE_EQ(o.class_prior, 0.5);
  EXPECT_FALSE(o.class_prior_keeps_kind);
  EXPECT_TRUE(loadDefaultPipelineOptions().class_prior_keeps_kind);
  std::string body = shippedBody();
  body.replace(body.find("class_prior: 0.5"), 16, "class_prior: -1");
  try {
    loadPipelineOptions(writeConfig(dir, body));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("class_prior"), std::string::npos) << e.what();
  }
  body = shippedBody();
  body.replace(body.find("scope: all"), 10, "scope: most");
  try {
    loadPipelineOptions(writeConfig(dir, body));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("class_prior_scope"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'most'"), std::string::npos) << e.what();
  }
}

TEST(PipelineOptionsTest, TestTimeFlipsAreReadAndChecked) {
  testing::TempDir dir;
  EXPECT_EQ(loadPipelineOptions(writeConfig(dir, shippedBody())).test_time_flips, 2);
  EXPECT_EQ(loadDefaultPipelineOptions().test_time_flips, 0);  // the real-time default
  std::string body = shippedBody();
  body.replace(body.find("test_time_flips: 2"), 18, "test_time_flips: 4");
  try {
    loadPipelineOptions(writeConfig(dir, body));
    FAIL() << "4 flips were accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("test_time_flips"), std::string::npos) << e.what();
  }
}

TEST(PipelineOptionsTest, UpsampleIsReadAndChecked) {
  testing::TempDir dir;
  EXPECT_FALSE(loadPipelineOptions(writeConfig(dir, shippedBody())).upsample_to_parent);
  EXPECT_TRUE(loadDefaultPipelineOptions().upsample_to_parent);
  std::string body = shippedBody();
  body.replace(body.find("upsample: nearest"), 17, "upsample: bilinear");
  try {
    loadPipelineOptions(writeConfig(dir, body));
    FAIL() << "an unknown upsampling was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("pipeline.upsample"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'bilinear'"), std::string::npos) << e.what();
  }
}

TEST(PipelineOptionsTest, UnknownKeyIsNamed) {
  testing::TempDir dir;
  try {
    loadPipelineOptions(writeConfig(dir, shippedBody("  batch: 4\n")));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("pipeline.batch"), std::string::npos) << e.what();
  }
}

TEST(PipelineOptionsTest, RepeatedKeyIsAnError) {
  testing::TempDir dir;
  try {
    loadPipelineOptions(writeConfig(dir, shippedBody("  threads: 8\n")));  // threads twice
    FAIL() << "a repeated key was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("pipeline.threads"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("duplicate"), std::string::npos) << e.what();
  }
}

TEST(PipelineOptionsTest, ThreadsMustBeAPositiveInteger) {
  for (const std::string bad : {"0", "two", "-1"}) {
    testing::TempDir dir;
    std::string body = shippedBody();
    body.replace(body.find("threads: 2"), 10, "threads: " + bad);
    try {
      loadPipelineOptions(writeConfig(dir, body));
      FAIL() << "threads " << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kConfig);
      EXPECT_NE(std::string(e.what()).find("pipeline.threads"), std::string::npos) << e.what();
    }
  }
}

TEST(PipelineOptionsTest, UnknownTopLevelSectionIsNamed) {
  testing::TempDir dir;
  try {
    loadPipelineOptions(writeConfig(dir, shippedBody() + "pipelines:\n  threads: 2\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pipelines"), std::string::npos) << e.what();
  }
}

TEST(PipelineOptionsTest, UnknownBackendIsNamed) {
  testing::TempDir dir;
  try {
    loadPipelineOptions(writeConfig(dir, shippedBody("", "magic")));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("backend 'magic'"), std::string::npos) << e.what();
  }
}

TEST(PipelineOptionsTest, MissingStageFileIsIoError) {
  testing::TempDir dir;
  std::string body = shippedBody();
  body.replace(body.find(defaultConfigDir() + "/tracking.yaml"), (defaultConfigDir() + "/tracking.yaml").size(),
               "/nonexistent/tracking.yaml");
  try {
    loadPipelineOptions(writeConfig(dir, body));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tracking.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace pls4d::pipeline
