// Checkpoints that made LibTorch's own exceptions escape the loaders, which promise
// pls4d::Error. Each test failed before its fix.
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::model {
namespace {

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// fuzz_checkpoint: a record naming an unknown TorchScript type makes torch::jit::load throw
// torch::jit::ErrorReport, which is no c10::Error (terminate called after throwing an instance
// of 'torch::jit::ErrorReport': Unknown type name '__torch__.Modulf').
TEST(CheckpointRegressionTest, UnknownTypeInTheArchiveIsAnError) {
  testing::TempDir dir;
  PanopticNet net(loadShippedArchitecture("tiny_test"));
  const auto good = dir.path() / "good.pt";
  saveCheckpoint(good.string(), net);
  std::string bytes = readBytes(good);
  const std::string type = "__torch__\nModule";
  const auto at = bytes.find(type);
  ASSERT_NE(at, std::string::npos);
  bytes[at + type.size() - 1] = 'f';
  const auto bad = dir.path() / "bad.pt";
  std::ofstream(bad, std::ios::binary) << bytes;
  EXPECT_THROW(readCheckpointInfo(bad.string()), Error);
  EXPECT_THROW(loadCheckpoint(bad.string()), Error);
}

// Found while fixing the above: "parameters" as a dict of something other than tensors made
// toTypedDict throw c10::Error.
TEST(CheckpointRegressionTest, ParametersThatAreNotTensorsAreAnError) {
  testing::TempDir dir;
  PanopticNet net(loadShippedArchitecture("tiny_test"));
  c10::Dict<std::string, std::int64_t> numbers;
  numbers.insert("encoder.0.weight", 1);
  torch::serialize::OutputArchive archive;
  archive.write("tag", c10::IValue(std::string("pls4d-checkpoint")));
  archive.write("format_version", c10::IValue(static_cast<std::int64_t>(kCheckpointFormatVersion)));
  archive.write("architecture_yaml", c10::IValue(net->architecture().yaml_text));
  archive.write("parameters", c10::IValue(numbers));
  const auto path = (dir.path() / "numbers.pt").string();
  archive.save_to(path);
  try {
    readCheckpointInfo(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
    EXPECT_NE(e.where().find("parameters"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::model
