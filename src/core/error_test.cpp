#include "core/error.h"

#include <gtest/gtest.h>

namespace speechface {

TEST(FileLoc, FormatsOnlyTheKnownParts) {
  EXPECT_EQ((FileLoc{"scene.toml", 3, 7}.str()), "scene.toml:3:7");
  EXPECT_EQ((FileLoc{"scene.toml", 3, 0}.str()), "scene.toml:3");
  EXPECT_EQ((FileLoc{"scene.toml", 0, 0}.str()), "scene.toml");
}

TEST(Error, MessageStartsWithThePlace) {
  Error e(FileLoc{"a.lab", 12, 1}, "expected 'start end phone'");
  EXPECT_STREQ(e.what(), "a.lab:12:1: expected 'start end phone'");
}

TEST(Error, FailInFileNamesTheFile) {
  try {
    fail_in_file("x/y.wav", "truncated");
    FAIL() << "fail_in_file returned";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "x/y.wav: truncated");
  }
}

}  // namespace speechface
