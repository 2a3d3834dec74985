#include "pls4d/core/error.hpp"

#include <gtest/gtest.h>

namespace pls4d {

TEST(ErrorTest, MessageNamesWhereAndWhat) {
  const Error e(ErrorCode::kFormat, "seq/velodyne/000001.bin", "size 17 is not a multiple of 16");
  EXPECT_STREQ(e.what(), "seq/velodyne/000001.bin: size 17 is not a multiple of 16");
  EXPECT_EQ(e.code(), ErrorCode::kFormat);
  EXPECT_EQ(e.where(), "seq/velodyne/000001.bin");
  EXPECT_STREQ(toString(e.code()), "format");
}

}  // namespace pls4d
