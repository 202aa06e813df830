#include "render/render_job.h"

#include <gtest/gtest.h>

#include "testing.h"

namespace speechface::render {
namespace {

// `render --frames --out --resume`: what is not given stays the scene's.
TEST(RenderJobOptions, TheCommandLineOverridesOnlyWhatItGives) {
  const RenderJobOptions none = render_job_options("", "", false);
  EXPECT_FALSE(none.first_frame || none.last_frame || none.out || none.resume);
  const RenderJobOptions range = render_job_options("3-7", "out/x", true);
  EXPECT_EQ(range.first_frame, 3);
  EXPECT_EQ(range.last_frame, 7);
  EXPECT_EQ(range.out, std::filesystem::path("out/x"));
  EXPECT_TRUE(range.resume);
  const RenderJobOptions one = render_job_options("12", "", false);
  EXPECT_EQ(one.first_frame, 12);
  EXPECT_EQ(one.last_frame, 12);
  EXPECT_NE(testing::error_message([] { render_job_options("7-3", "", false); }).find("--frames"), std::string::npos);
}

}  // namespace
}  // namespace speechface::render
