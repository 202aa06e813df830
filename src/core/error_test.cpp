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

#include "core/toml_place.h"

namespace speechface {
namespace {

TEST(TomlPlace, DidYouMeanSuggestsOnlyCloseKeys) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(did_you_mean("silence_phone", {"silence_phones", "units"}), " (did you mean 'silence_phones'?)");
  EXPECT_EQ(did_you_mean("colour", {"position", "target"}), "");
  const toml::table t = toml::parse("a = 1\n  b = 2\n");
  const FileLoc at = toml_place("x.toml", t.get("b")->source());
  EXPECT_EQ(at.str(), "x.toml:2:7");
}

}  // namespace
}  // namespace speechface
