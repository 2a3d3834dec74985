#include "pls4d/clustering/clustering_options.hpp"

#include <string>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::clustering {
namespace {

const char* kValid = R"(
clustering:
  membership: reference_sum
  use_embedding: false
  use_xyz: true
  use_time: true
  seed_min_objectness: 0.6
  seeds_from_current_scan: true
  membership_threshold: 0.4
  gate_radius_m: 3.0
  min_cluster_size: 5
  variance_epsilon: 0.001
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

void expectConfigError(const std::string& yaml, const std::string& fragment) {
  try {
    parseClusteringOptions(yaml, "test.yaml");
    FAIL() << "expected an error mentioning '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(ClusteringOptionsTest, ShippedConfigLoadsWithPaperValuesAndTheSeedThresholdOfTheFolds) {
  const auto o = loadDefaultClusteringOptions();
  EXPECT_EQ(o.membership, Membership::kGaussian);
  EXPECT_TRUE(o.use_embedding && o.use_xyz && o.use_time);
  EXPECT_FLOAT_EQ(o.seed_min_objectness, 0.3f);  // chosen on the cross-validation folds (README)
  EXPECT_FLOAT_EQ(o.membership_threshold, 0.5f);
  EXPECT_NEAR(o.gate_radius_m, 3.0f, 1e-6);  // chosen on the folds (the reference: 4.47)
  EXPECT_EQ(o.min_cluster_size, 2);
  EXPECT_TRUE(o.seeds_from_current_scan);  // chosen on the folds
}

TEST(ClusteringOptionsTest, ParsesEveryField) {
  const auto o = parseClusteringOptions(kValid, "test.yaml");
  EXPECT_EQ(o.membership, Membership::kReferenceSum);
  EXPECT_FALSE(o.use_embedding);
  EXPECT_FLOAT_EQ(o.seed_min_objectness, 0.6f);
  EXPECT_TRUE(o.seeds_from_current_scan);
  EXPECT_FLOAT_EQ(o.membership_threshold, 0.4f);
  EXPECT_FLOAT_EQ(o.gate_radius_m, 3.0f);
  EXPECT_EQ(o.min_cluster_size, 5);
  EXPECT_FLOAT_EQ(o.variance_epsilon, 0.001f);
}

TEST(ClusteringOptionsTest, MissingFileIsIoError) {
  pls4d::testing::TempDir dir;
  try {
    loadClusteringOptions((dir.path() / "absent.yaml").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("absent.yaml"), std::string::npos);
  }
}

TEST(ClusteringOptionsTest, RejectsMissingSectionKeyAndUnknownKey) {
  expectConfigError("other: 1\n", "clustering");
  expectConfigError(replaced(kValid, "  min_cluster_size: 5\n", ""), "min_cluster_size");
  expectConfigError(std::string(kValid) + "  gate_radus_m: 2\n", "gate_radus_m");
  expectConfigError("clustering: [1, 2\n", "YAML syntax");
}

TEST(ClusteringOptionsTest, RejectsBadValues) {
  expectConfigError(replaced(kValid, "reference_sum", "cosine"), "membership");
  expectConfigError(replaced(kValid, "gate_radius_m: 3.0", "gate_radius_m: -1"), "gate_radius_m");
  expectConfigError(replaced(kValid, "gate_radius_m: 3.0", "gate_radius_m: far"), "gate_radius_m");
  expectConfigError(replaced(kValid, "membership_threshold: 0.4", "membership_threshold: 0"), "membership_threshold");
  expectConfigError(replaced(kValid, "seed_min_objectness: 0.6", "seed_min_objectness: 1.5"), "seed_min_objectness");
  expectConfigError(replaced(kValid, "min_cluster_size: 5", "min_cluster_size: 0"), "min_cluster_size");
  expectConfigError(replaced(kValid, "variance_epsilon: 0.001", "variance_epsilon: -1"), "variance_epsilon");
  expectConfigError(replaced(replaced(kValid, "use_xyz: true", "use_xyz: false"), "use_time: true", "use_time: false"),
                    "at least one");
}

}  // namespace pls4d::clustering
