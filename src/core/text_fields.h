// Small text helpers of the line-oriented readers (TRC, CSV markers, corpus lists):
// fields, trimming, BOMs, exact numbers; lists joined for messages.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace speechface::text {

// Splits on every `sep`, keeping empty fields ("a,,b" -> "a", "", "b").
std::vector<std::string_view> split_fields(std::string_view line, char sep);

// Leading/trailing spaces, tabs and a trailing '\r' removed.
std::string_view trim(std::string_view s);

// `text` without a leading UTF-8 byte-order mark (spreadsheet exports start with one).
std::string_view strip_bom(std::string_view text);

// The whole (trimmed) field as a number, or nothing when it is not one.
std::optional<double> parse_double(std::string_view field);
std::optional<long> parse_long(std::string_view field);

// A byte below 0x20 or DEL: a newline, tab or escape, which ends a line of a generated script
// or corrupts a terminal. Names that go into scripts and paths refuse them (issue 35).
inline bool is_control_character(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }
bool has_control_character(std::string_view s);

// The items with `sep` between them ("a, b"); "" for none.
std::string join(const std::vector<std::string>& items, std::string_view sep);

// The shortest decimal text that reads back as exactly `value`.
std::string format_exact(double value);

}  // namespace speechface::text
