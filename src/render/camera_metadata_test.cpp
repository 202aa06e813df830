#include "render/camera_metadata.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <fstream>

#include "render/exr.h"
#include "render/render_job.h"
#include "scene/scene_file.h"
#include "testing.h"
#include "vk/context.h"

namespace speechface::render {
namespace {
namespace fs = std::filesystem;

// Issue 18: worldToCamera / worldToNDC in the header must reproject a known 3-D point to
// the pixel it was drawn at within 0.5 px. A small cube is rendered off-centre; the centroid
// of its id pixels is where its centre lands (a 6-unit cube at 600 units: perspective moves
// the centroid by far less than a pixel).
TEST(CameraMetadata, HeaderMatricesReprojectAPointToItsPixel) {
  std::string why;
  auto probe = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(probe, "no Vulkan device: " << why);
  probe.reset();
  testing::TempDir dir;
  const glm::vec3 c(40.0f, -25.0f, 10.0f);
  {
    std::ofstream obj(dir.path() / "cube.obj");
    obj << "g skin\n";
    for (int i = 0; i < 8; ++i)
      obj << "v " << c.x + ((i & 1) ? 3 : -3) << ' ' << c.y + ((i & 2) ? 3 : -3) << ' ' << c.z + ((i & 4) ? 3 : -3) << "\n";
    obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  std::ofstream(dir.path() / "scene.toml") << "[output]\nfolder = \"out\"\nwidth = 320\nheight = 200\n"
                                              "aovs = [\"beauty\", \"id\"]\nfirst_frame = 0\nlast_frame = 0\n"
                                              "[camera]\nposition = [60, 80, 600]\ntarget = [0, 0, 0]\nfov = 20\n"
                                              "[render]\nsubdivision = 0\nsamples = 1\n"
                                              "[head]\nrig = \"cube.obj\"\n";
  const scene::Scene scene = scene::load_scene(dir.path() / "scene.toml");
  RenderJobOptions options;
  options.quiet = true;
  run_render_job(scene, options);
  const fs::path exr = dir.path() / "out" / scene::frame_file_name(scene.output.pattern, 0);

  auto in = OIIO::ImageInput::open(exr.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  const OIIO::ParamValue* ndc = spec.find_attribute("worldToNDC", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::MATRIX44));
  const OIIO::ParamValue* cam = spec.find_attribute("worldToCamera", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::MATRIX44));
  ASSERT_TRUE(ndc && cam);
  EXPECT_GT(spec.get_float_attribute("camera:focal_length_mm"), 0.0f);
  in->close();
  // Row vector times the row-major matrix, as OpenEXR defines it.
  const float* m = static_cast<const float*>(ndc->data());
  const float p[4] = {c.x, c.y, c.z, 1.0f};
  float q[4] = {0, 0, 0, 0};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) q[col] += p[row] * m[row * 4 + col];
  const double px = (q[0] / q[3] + 1.0) / 2.0 * 320.0, py = (1.0 - q[1] / q[3]) / 2.0 * 200.0;
  // The camera looks along -z in camera space: the cube (in front of it) has negative z.
  const float* v = static_cast<const float*>(cam->data());
  EXPECT_LT(p[0] * v[2] + p[1] * v[6] + p[2] * v[10] + v[14], 0.0f);

  const Image image = read_image(exr);
  const int id = image.channel_index("id");
  ASSERT_GE(id, 0);
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y, id) > 0.5f) sx += x + 0.5, sy += y + 0.5, n += 1;
  ASSERT_GT(n, 20) << "the cube should cover some pixels";
  std::printf("reprojected (%.2f, %.2f), drawn at (%.2f, %.2f) over %.0f pixels\n", px, py, sx / n, sy / n, n);
  EXPECT_NEAR(sx / n, px, 0.5);
  EXPECT_NEAR(sy / n, py, 0.5);
  // And the matrices are not the identity: the cube is off the image centre.
  EXPECT_GT(std::abs(px - 160.0), 5.0);
}

TEST(CameraMetadata, ExrMatrixIsTheTransposeRowMajor) {
  glm::mat4 m(1.0f);
  m[3][0] = 5.0f;  // glm: column 3, row 0 (a translation in x)
  const auto e = exr_matrix(m);
  EXPECT_EQ(e[12], 5.0f);  // OpenEXR: row 3 holds the translation (p M with row vectors)
  EXPECT_EQ(e[3], 0.0f);
}

}  // namespace
}  // namespace speechface::render
