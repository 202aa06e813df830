#include "render/preview_writer.h"

#include <gtest/gtest.h>

#include <Imath/half.h>

#include <cmath>
#include <limits>

namespace speechface::render {

// The table gives what converting the stored half would: every half value (the 65536 the
// table holds, read back through floats), values between halves (rounded as the EXR writer
// rounds), the sRGB curve's linear toe, and out-of-range values clamped.
TEST(StoredSrgb8, IsTheSrgbOfTheValueRoundedToHalf) {
  for (uint32_t bits = 0; bits < 65536; ++bits) {
    Imath::half h;
    h.setBits(static_cast<uint16_t>(bits));
    const float v = static_cast<float>(h);
    if (std::isnan(v)) continue;
    ASSERT_EQ(stored_srgb8(v), srgb8(v)) << "half bits " << bits;
  }
  for (float v = -0.25f; v < 1.5f; v += 0.000137f)
    ASSERT_EQ(stored_srgb8(v), srgb8(static_cast<float>(Imath::half(v)))) << v;
  EXPECT_EQ(stored_srgb8(0.002f), srgb8(static_cast<float>(Imath::half(0.002f))));  // below 0.0031308: linear
  EXPECT_EQ(stored_srgb8(-3.0f), 0);
  EXPECT_EQ(stored_srgb8(1e6f), 255);
  EXPECT_EQ(stored_srgb8(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(stored_srgb8(std::nanf("")), 0);
  EXPECT_EQ(stored_srgb8(0.5f), 188);  // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354 -> 187.5 -> 188
}

}  // namespace speechface::render
