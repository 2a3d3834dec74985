#include "test_topics.hpp"

#include <unistd.h>

#include <atomic>

namespace pls4d::transport::testing {

std::string uniqueTopic(const std::string& base) {
  static std::atomic<int> counter{0};
  return "pls4d_test/" + base + "/" + std::to_string(::getpid()) + "/" + std::to_string(counter++);
}

}  // namespace pls4d::transport::testing
