// Checkpoints that made LibTorch's own exceptions escape the loaders, which promise
// pls4d::Error. Each test failed before its fix.
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <torch/serialize.h>

#include <sys/resource.h>

#include <csignal>

#include <filesystem>
#include <vector>

#include "pls4d/core/error.hpp"
#include "pls4d/model/checkpoint.hpp"
#include "child_process_read.hpp"  // libs/model/src
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::model {
namespace {

std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A checkpoint of format 2 made of the given records (what saveCheckpoint writes, and whatever a
// test wants instead).
void writeRecords(const std::filesystem::path& path, const c10::impl::GenericDict& records) {
  const auto bytes = torch::pickle_save(c10::IValue(records));
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

c10::impl::GenericDict recordsOf(PanopticNet& net) {
  c10::impl::GenericDict records(c10::StringType::get(), c10::AnyType::get());
  records.insert(std::string("tag"), std::string("pls4d-checkpoint"));
  records.insert(std::string("format_version"), static_cast<std::int64_t>(kCheckpointFormatVersion));
  records.insert(std::string("architecture_yaml"), net->architecture().yaml_text);
  return records;
}

// A checkpoint of the tiny network whose first parameter is `first` instead: loading it must be
// Error(kModel) naming that parameter.
void expectFirstParameterNamed(const c10::IValue& first, const std::string& file) {
  testing::TempDir dir;
  PanopticNet net(loadShippedArchitecture("tiny_test"));
  c10::impl::GenericDict params(c10::StringType::get(), c10::TensorType::get());
  bool is_first = true;
  for (const auto& p : net->named_parameters()) {
    params.insert(p.key(), is_first ? first : c10::IValue(p.value().detach().clone()));
    is_first = false;
  }
  for (const auto& b : net->named_buffers()) params.insert(b.key(), c10::IValue(b.value().detach().clone()));
  auto records = recordsOf(net);
  records.insert(std::string("parameters"), c10::IValue(params));
  const auto path = dir.path() / file;
  writeRecords(path, records);
  try {
    loadCheckpoint(path.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
    EXPECT_NE(std::string(e.what()).find(net->named_parameters().begin()->key()), std::string::npos) << e.what();
  }
}

// fuzz_checkpoint: format 1 was a TorchScript archive, and this input (mutated from one) made
// LibTorch 1.13's TorchScript importer dereference a wild pointer (SEGV in
// ScriptTypeParser::parseClassConstant, under torch::jit::load). Format 2 is read with
// pickle_load, which imports no code.
TEST(CheckpointRegressionTest, ATorchScriptArchiveThatCrashedTheImporterIsAnError) {
  const std::filesystem::path input = PLS4D_FUZZ_SEED_DIR "/checkpoint/regression-torchscript-importer-segv";
  ASSERT_TRUE(std::filesystem::exists(input)) << input;
  EXPECT_THROW(readCheckpointInfo(input.string()), Error);
  EXPECT_THROW(loadCheckpoint(input.string()), Error);
}

// fuzz_checkpoint: a zip directory naming ranges past the end of the input made LibTorch 1.13's
// in-memory reader (torch::pickle_load(bytes)) memcpy from outside its buffer (SEGV under
// mz_zip_reader_init; whether it faults depends on what lies beyond). The loader reads the file
// through LibTorch's file reader, which bounds every read.
TEST(CheckpointRegressionTest, AZipDirectoryPastTheEndOfTheFileIsAnError) {
  const std::filesystem::path input = PLS4D_FUZZ_SEED_DIR "/checkpoint/regression-zip-directory-past-the-buffer";
  ASSERT_TRUE(std::filesystem::exists(input)) << input;
  try {
    readCheckpointInfo(input.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
    EXPECT_NE(std::string(e.what()).find("not a readable checkpoint archive"), std::string::npos) << e.what();
  }
}

// fuzz_checkpoint: a 15 kB file whose pickle states a memo index of about 670 million made
// LibTorch's unpickler size its memo table at 10.7 GB (malloc under Unpickler::setInput); the
// process grew to 21 GB and was killed. The read now runs under an address-space cap.
TEST(CheckpointRegressionTest, APickleAskingForGigabytesIsAnErrorNotAMemoryGrab) {
  const std::filesystem::path input = PLS4D_FUZZ_SEED_DIR "/checkpoint/regression-memo-index-asks-10gb";
  ASSERT_TRUE(std::filesystem::exists(input)) << input;
  rlimit as_before{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &as_before), 0);
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  EXPECT_THROW(readCheckpointInfo(input.string()), Error);
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 1024 * 1024) << "kB of peak RSS added";  // < 1 GB
  rlimit as{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &as), 0);
  EXPECT_EQ(as.rlim_cur, as_before.rlim_cur) << "the cap outlived the read";
  // A good checkpoint still loads under the cap.
  testing::TempDir dir;
  PanopticNet net(loadShippedArchitecture("tiny_test"));
  const auto good = dir.path() / "good.pt";
  saveCheckpoint(good.string(), net);
  EXPECT_NO_THROW(loadCheckpoint(good.string()));
}

// A format-1 checkpoint (the shipped model before format 2) is named as such, not as garbage.
TEST(CheckpointRegressionTest, AFormatOneCheckpointIsNamedAsSuch) {
  testing::TempDir dir;
  PanopticNet net(loadShippedArchitecture("tiny_test"));
  torch::serialize::OutputArchive archive;
  archive.write("tag", c10::IValue(std::string("pls4d-checkpoint")));
  archive.write("format_version", c10::IValue(static_cast<std::int64_t>(1)));
  const auto path = (dir.path() / "old.pt").string();
  archive.save_to(path);
  try {
    readCheckpointInfo(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
    EXPECT_NE(std::string(e.what()).find("format 1"), std::string::npos) << e.what();
  }
}

// fuzz_checkpoint: a record naming an unknown type made LibTorch throw torch::jit::ErrorReport,
// which is no c10::Error (format 1: "Unknown type name '__torch__.Modulf'"). In format 2 the
// tensors name torch._utils._rebuild_tensor_v2; an unknown global there must be an Error too.
TEST(CheckpointRegressionTest, UnknownTypeInTheArchiveIsAnError) {
  testing::TempDir dir;
  PanopticNet net(loadShippedArchitecture("tiny_test"));
  const auto good = dir.path() / "good.pt";
  saveCheckpoint(good.string(), net);
  std::string bytes = readBytes(good);
  const std::string type = "_rebuild_tensor_v2";
  const auto at = bytes.find(type);
  ASSERT_NE(at, std::string::npos);
  bytes[at + type.size() - 1] = '7';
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
  auto records = recordsOf(net);
  records.insert(std::string("parameters"), c10::IValue(numbers));
  const auto path = dir.path() / "numbers.pt";
  writeRecords(path, records);
  try {
    readCheckpointInfo(path.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
    EXPECT_NE(e.where().find("parameters"), std::string::npos) << e.what();
  }
}

// fuzz_checkpoint: a parameters dict declared Dict[str, Tensor] holding a None passed the typed
// view (it checks the declared types only), and the first access threw c10::Error past the
// loader (std::terminate). Every value is checked to be a tensor first.
TEST(CheckpointRegressionTest, ANoneWhereATensorIsDeclaredIsAnError) {
  const std::filesystem::path input = PLS4D_FUZZ_SEED_DIR "/checkpoint/regression-none-where-a-tensor-is-declared";
  ASSERT_TRUE(std::filesystem::exists(input)) << input;
  EXPECT_THROW(loadCheckpoint(input.string()), Error);
  expectFirstParameterNamed(c10::IValue(), "none.pt");
}

// fuzz_checkpoint (UBSan): a parameter with no elements has no storage, and the loader copied
// its 0 bytes to data_ptr(), which is null: memcpy to null is undefined even for 0 bytes. The
// normal build does not notice; UBSan (scripts/fuzz, scripts/test --sanitize) stops on it. Such a
// parameter is now a named shape error like any other.
TEST(CheckpointRegressionTest, AnEmptyParameterIsANamedErrorWithoutUndefinedBehaviour) {
  const std::filesystem::path input = PLS4D_FUZZ_SEED_DIR "/checkpoint/regression-empty-tensor";
  ASSERT_TRUE(std::filesystem::exists(input)) << input;
  EXPECT_THROW(loadCheckpoint(input.string()), Error);
  expectFirstParameterNamed(c10::IValue(torch::empty({0})), "empty.pt");
}

// fuzz_checkpoint: after 600k inputs this file made LibTorch 1.13's Unpickler::run read a wild
// address (SEGV inside libtorch_cpu). It depended on the fuzzer's heap (replayed alone it does not
// fault), so this test guards the outcome, not the crash: the loader reads a file in a child
// process and only parses what the child hands back, so any such crash is the child's.
TEST(CheckpointRegressionTest, ACrashInTheReadersChildIsANamedError) {
  // A child that dies by a signal, as it would inside the unpickler.
  try {
    detail::runInChild([]() -> std::string { std::raise(SIGSEGV); return ""; }, 1024, "crash.pt");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kModel);
    EXPECT_EQ(e.where(), "crash.pt");
    EXPECT_NE(std::string(e.what()).find("crashed"), std::string::npos) << e.what();
  }
  // A pls4d::Error in the child comes back whole; the child's answer is bounded.
  try {
    detail::runInChild([]() -> std::string { throw Error(ErrorCode::kIo, "a.pt: field", "why"); }, 1024, "a.pt");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), "a.pt: field");
    EXPECT_EQ(e.message(), "why");
  }
  EXPECT_THROW(detail::runInChild([] { return std::string(4096, 'x'); }, 1024, "big.pt"), Error);
  EXPECT_EQ(detail::runInChild([] { return std::string("bytes"); }, 1024, "ok.pt"), "bytes");
}

TEST(CheckpointRegressionTest, AFileThatCrashedLibTorchsUnpicklerIsAnError) {
  const std::filesystem::path input = PLS4D_FUZZ_SEED_DIR "/checkpoint/regression-unpickler-reads-a-wild-address";
  ASSERT_TRUE(std::filesystem::exists(input)) << input;
  EXPECT_THROW(readCheckpointInfo(input.string()), Error);
  EXPECT_THROW(loadCheckpoint(input.string()), Error);
}

// Records of the wrong kind, or none at all, are named errors too.
TEST(CheckpointRegressionTest, ANonDictOrMisTypedRecordsAreErrors) {
  testing::TempDir dir;
  const auto list = dir.path() / "list.pt";
  const auto bytes = torch::pickle_save(c10::IValue(std::vector<std::int64_t>{1, 2}));
  std::ofstream(list, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_THROW(readCheckpointInfo(list.string()), Error);
  PanopticNet net(loadShippedArchitecture("tiny_test"));
  auto records = recordsOf(net);
  records.insert_or_assign(std::string("format_version"), std::string("2"));
  const auto wrong = dir.path() / "wrong.pt";
  writeRecords(wrong, records);
  try {
    readCheckpointInfo(wrong.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.where().find("format_version"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::model
