#pragma once
// runInChild: runs a reader in a forked child and returns the bytes it produced. For readers that
// are not memory-safe on hostile input (LibTorch 1.13's unpickler, fuzz_checkpoint): a crash, a
// wild write or a loop happens in the child, and this process only ever parses the child's bytes.
#include <cstddef>
#include <functional>
#include <string>

namespace pls4d::model::detail {

// `read` runs in a child with the default actions for crash signals and 60 s to finish. A
// pls4d::Error it throws comes back here with its code, where and message; any other exception
// and a child that dies or produces more than max_bytes are Error(kModel, where, ...). Where no
// child can be made (fork fails), `read` runs here.
std::string runInChild(const std::function<std::string()>& read, std::size_t max_bytes, const std::string& where);

}  // namespace pls4d::model::detail
