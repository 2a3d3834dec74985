#pragma once
#include <string>

namespace pls4d::transport::testing {

// A topic name no other test process uses: "pls4d_test/<base>/<pid>/<counter>".
std::string uniqueTopic(const std::string& base);

}  // namespace pls4d::transport::testing
