#include "pls4d/model/training_log.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "pls4d/core/error.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::model {
namespace {

std::filesystem::path write(const testing::TempDir& dir, const std::string& text) {
  const auto p = dir.path() / "train_log.jsonl";
  std::ofstream(p) << text;
  return p;
}

TEST(TrainingLogTest, ReadsEveryNumericFieldAsACurveOverTheIterations) {
  testing::TempDir dir;
  const auto curves = readTrainingLog(write(dir,
                                            "{\"iteration\": 10, \"loss\": 3.5, \"ce\": 2.0, \"it_per_s\": 1.5}\n"
                                            "\n"
                                            "{\"iteration\": 20, \"loss\": 2.5, \"ce\": 1.0, \"note\": \"x\"}\n"
                                            "{\"iteration\": 20, \"val_s_cls\": 0.25, \"val_lstq\": 0.2}\n"));
  ASSERT_EQ(curves.size(), 5u);  // loss, ce, it_per_s, val_s_cls, val_lstq; not the string
  EXPECT_EQ(curves.at("loss").iteration, (std::vector<double>{10, 20}));
  EXPECT_EQ(curves.at("loss").value, (std::vector<double>{3.5, 2.5}));
  EXPECT_EQ(curves.at("val_s_cls").iteration, std::vector<double>{20});
  EXPECT_EQ(curves.at("val_lstq").value, std::vector<double>{0.2});
  EXPECT_EQ(curves.count("note"), 0u);
}

TEST(TrainingLogTest, ABadLineIsAnErrorNamingFileAndLine) {
  testing::TempDir dir;
  for (const char* bad : {"{\"iteration\": 1}\n{\"loss\": 2\n", "{\"iteration\": 1}\n[1, 2]\n",
                          "{\"iteration\": 1}\n{\"iteration\": \"2\", \"loss\": 1}\n"}) {
    const auto path = write(dir, bad);
    try {
      readTrainingLog(path);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kFormat);
      EXPECT_EQ(e.where(), path.string() + ":2") << e.what();
    }
  }
  try {
    readTrainingLog(dir.path() / "absent.jsonl");
    ADD_FAILURE() << "a missing file accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
  }
}

}  // namespace
}  // namespace pls4d::model
