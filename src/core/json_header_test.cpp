#include "core/json_header.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "testing.h"

namespace speechface {
namespace {

std::string header_error(const char* text, bool version_required = false) {
  return testing::error_message(
      [&] { check_json_header("a.json", nlohmann::json::parse(text), "speechface-x", 2, version_required); });
}

TEST(JsonHeader, AcceptsItsFormatAtAnyVersionItReads) {
  EXPECT_EQ(header_error(R"({"format": "speechface-x", "version": 1})"), "(no error)");
  EXPECT_EQ(header_error(R"({"format": "speechface-x", "version": 2})"), "(no error)");
  EXPECT_EQ(header_error(R"({"format": "speechface-x"})"), "(no error)");
}

// A fuzzer's finding (CI, stop 46): a version of 1e30 was cast to int, which is undefined.
// Every version that is not a whole number this build reads is named, never converted.
TEST(JsonHeader, RefusesForeignFormatsAndVersionsThatAreNotWholeNumbersItReads) {
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {
      {R"([1])", "expected a JSON object"},
      {R"({"format": "speechface-y", "version": 1})", "\"format\" must be \"speechface-x\""},
      {R"({"format": 7})", "\"format\" must be"},
      {R"({"format": "speechface-x", "version": 1e30})", "\"version\": expected a whole number from 1, got 1e+30"},
      {R"({"format": "speechface-x", "version": -1e30})", "expected a whole number"},
      {R"({"format": "speechface-x", "version": 0})", "expected a whole number"},
      {R"({"format": "speechface-x", "version": "1"})", "expected a whole number"},
      {R"({"format": "speechface-x", "version": 3})", "newer speechface (version 3; this one reads up to 2)"},
      {R"({"format": "speechface-x", "version": 18446744073709551615})", "newer speechface"},
  };
  for (const Case& c : cases) {
    const std::string message = header_error(c.text);
    EXPECT_NE(message.find("a.json: "), std::string::npos) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.text << " -> " << message;
  }
  EXPECT_NE(header_error(R"({"format": "speechface-x"})", true).find("missing \"version\""), std::string::npos);
}

}  // namespace
}  // namespace speechface
