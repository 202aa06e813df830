#include "core/progress.h"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

namespace speechface {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line.substr(0, line.find(',')));
  return lines;
}

// Not a terminal (the capture is a file): one plain line per step, cut here at the rate.
TEST(StagedProgress, EachStageGetsItsOwnBarWithTheTotalOfItsFirstReport) {
  ::testing::internal::CaptureStderr();
  {
    StagedProgress progress("face eval", "utterances");
    progress.advance("train", 2);
    progress.advance("train", 2);
    progress.advance("test", 3);
    progress.finish();
  }
  EXPECT_EQ(lines_of(::testing::internal::GetCapturedStderr()),
            (std::vector<std::string>{"face eval: train: 1/2 utterances", "face eval: train: 2/2 utterances",
                                      "face eval: test: 1/3 utterances"}));
}

TEST(StagedProgress, TheEmptyStageIsTheLabelAlone) {
  ::testing::internal::CaptureStderr();
  {
    StagedProgress progress("hmm align", "utterances");
    progress.advance("", 4);
  }
  EXPECT_EQ(lines_of(::testing::internal::GetCapturedStderr()), std::vector<std::string>{"hmm align: 1/4 utterances"});
}

}  // namespace
}  // namespace speechface
