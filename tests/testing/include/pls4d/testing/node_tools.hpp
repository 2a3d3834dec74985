#pragma once
// The independent decoders of tests/node (Node.js + the npm packages scripts/setup installs
// with npm ci). Tests that use them run when they are there, skip with a message where they
// are not (npm could not reach its registry, or a clone without scripts/setup), and fail with
// CI=true, like the real-data tests: CI must never pass by skipping them.
#include <cstdlib>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "pls4d/testing/test_paths.hpp"

namespace pls4d::testing {

// /usr/bin/node, else the first `node` on PATH; empty when there is none.
std::string nodeExecutable();
// tests/node of this checkout (the checkers and their node_modules).
std::string nodeToolsDir();
// What is missing (node, or one of the pinned packages), or nullopt when all are there.
std::optional<std::string> nodeToolsMissing();

}  // namespace pls4d::testing

#define PLS4D_REQUIRE_NODE_TOOLS()                                                                          \
  if (const auto missing_ = ::pls4d::testing::nodeToolsMissing()) {                                         \
    switch (::pls4d::testing::realDataAction(false, std::getenv("CI"))) {                                  \
      case ::pls4d::testing::RealDataAction::kFail:                                                         \
        GTEST_FAIL() << "CI=true but " << *missing_ << " (scripts/setup installs nodejs, npm and tests/node)"; \
      default:                                                                                              \
        GTEST_SKIP() << *missing_ << ": test skipped (scripts/setup installs nodejs, npm and tests/node)";   \
    }                                                                                                       \
  }
