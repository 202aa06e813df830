#include "core/text_fields.h"

#include <gtest/gtest.h>

namespace speechface::text {
namespace {

TEST(Join, PutsTheSeparatorBetweenItemsOnly) {
  EXPECT_EQ(join({}, ", "), "");
  EXPECT_EQ(join({"a"}, ", "), "a");
  EXPECT_EQ(join({"a", "b", "c"}, ", "), "a, b, c");
  EXPECT_EQ(join({"", "b"}, " "), " b") << "an empty item keeps its place";
}

}  // namespace
}  // namespace speechface::text
