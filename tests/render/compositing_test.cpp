// Issue 18 on the real MakeHuman head: Cryptomatte mattes decoded from what a render job
// writes (manifest, ranks, coverage through antialiased lips), and motion vectors against
// the screen motion of tracked vertices of a jaw opening at a known rate.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <glm/gtc/matrix_transform.hpp>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/file.h"
#include "core/subprocess.h"
#include "fixtures/makehuman_rig.h"
#include "head/head_loader.h"
#include "head/rig_file.h"
#include "render/cryptomatte.h"
#include "render/head_renderer.h"
#include "render/preview_writer.h"
#include "render/render_job.h"
#include "scene/materials.h"
#include "scene/scene_file.h"
#include "testing.h"

namespace speechface {
namespace {
namespace fs = std::filesystem;

// The mouth_camera() below, in a scene file.
constexpr const char* kCamera = "[camera]\nposition = [0, 680, 480]\ntarget = [0, 665, 100]\nfov = 25\n";

// The real head's rig written to dir/rig; skips without ../shared's data or a Vulkan device.
class RigOnDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    SPEECHFACE_REQUIRE_SHARED_DATA(data);
    std::string why;
    auto probe = testing::try_create<vk::Context>(&why);
    SPEECHFACE_REQUIRE(probe, "no Vulkan device: " << why);
    head::write_rig(dir.path() / "rig", testing::makehuman_head_rig(data));
  }
  testing::TempDir dir;
};
class Cryptomatte : public RigOnDisk {};
class ChannelNames : public RigOnDisk {};
class Preview : public RigOnDisk {};
class ContactSheet : public RigOnDisk {};

TEST_F(Cryptomatte, MattesFromTheManifestCoverEveryPixelOnce) {
  // Jaw open: the teeth show through the lips, whose antialiased edges mix objects.
  std::ofstream(dir.path() / "scene.toml")
      << "[output]\nfolder = \"out\"\nwidth = 320\nheight = 240\naovs = [\"beauty\", \"cryptomatte\"]\n"
      << kCamera << "[[light]]\ntype = \"directional\"\ndirection = [-0.6, 0.55, 0.8]\nintensity = 1.3\n"
      << "[head]\nrig = \"rig/rig.json\"\n[animation]\nweights = [0.6, 0.0]\njaw_degrees = 14\n"
      << "[render]\nsubdivision = 2\nsamples = 4\ntransparent = true\n";
  render::RenderJobOptions options;
  options.quiet = true;
  render::run_render_job(scene::load_scene(dir.path() / "scene.toml"), options);
  const fs::path frame = dir.path() / "out" / "frame_0000.exr";

  // The metadata a compositor reads (what `oiiotool --info -v` lists).
  auto in = OIIO::ImageInput::open(frame.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  std::map<std::string, std::string> layers;  // layer name -> metadata prefix
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    if (name.rfind("cryptomatte/", 0) == 0 && name.size() > 5 && name.substr(name.size() - 5) == "/name")
      layers[p.get_string()] = name.substr(0, name.size() - 4);
  }
  ASSERT_EQ(layers.size(), 2u);
  const std::string object_prefix = layers.at("CryptoObject");
  EXPECT_EQ(spec.get_string_attribute(object_prefix + "hash"), "MurmurHash3_32");
  EXPECT_EQ(spec.get_string_attribute(object_prefix + "conversion"), "uint32_to_float32");
  for (int c = 0; c < spec.nchannels; ++c) {
    if (spec.channelnames[c].rfind("Crypto", 0) == 0) {
      EXPECT_EQ(spec.channelformat(c), OIIO::TypeDesc::FLOAT) << spec.channelnames[c] << " must stay 32-bit";
    }
  }
  in->close();

  const render::Image image = render::read_image(frame);
  const nlohmann::json manifest = nlohmann::json::parse(spec.get_string_attribute(object_prefix + "manifest"));
  ASSERT_GE(manifest.size(), 6u);  // skin, eyes, teeth rows, tongue ...
  const size_t n = static_cast<size_t>(image.width) * image.height;
  std::vector<float> total(n, 0.0f);
  std::vector<int> objects_in_pixel(n, 0);
  std::map<std::string, std::vector<float>> mattes;
  for (const auto& [name, hex] : manifest.items()) {
    const uint32_t bits = static_cast<uint32_t>(std::stoul(hex.get<std::string>(), nullptr, 16));
    EXPECT_EQ(bits, render::cryptomatte_hash(name)) << name;
    float id;
    std::memcpy(&id, &bits, sizeof id);
    mattes[name] = render::cryptomatte_matte(image, "CryptoObject", id);
    for (size_t i = 0; i < n; ++i) {
      total[i] += mattes[name][i];
      if (mattes[name][i] > 0.0f) ++objects_in_pixel[i];
    }
  }
  const int alpha = image.channel_index("A");
  int mixed_opaque = 0, partial_inner = 0;
  for (size_t i = 0; i < n; ++i) {
    const float a = image.pixels[i * image.channels.size() + static_cast<size_t>(alpha)];
    ASSERT_NEAR(total[i], a, 1e-3) << "pixel " << i % image.width << "," << i / image.width;
    if (a == 1.0f && objects_in_pixel[i] >= 2) {
      ++mixed_opaque;
      EXPECT_NEAR(total[i], 1.0f, 1e-3);
    }
    for (const char* inner : {"teeth_lower", "tongue"}) {
      const float m = mattes[inner][i];
      if (m > 0.0f && m < 1.0f) ++partial_inner;
    }
  }
  EXPECT_GT(mixed_opaque, 100) << "edges between objects inside the head, where mattes must sum to 1";
  EXPECT_GT(partial_inner, 10) << "the teeth's and tongue's mattes have antialiased edges";

  // The material layer merges objects of one material: both teeth rows are "teeth".
  const std::vector<float> teeth = render::cryptomatte_matte(image, "CryptoMaterial", render::cryptomatte_id("teeth"));
  for (size_t i = 0; i < n; ++i)
    ASSERT_NEAR(teeth[i], mattes["teeth_upper"][i] + mattes["teeth_lower"][i], 1e-6);
}

glm::vec2 pixel_of(const scene::Camera& c, glm::vec3 p, int width, int height) {
  glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(c.fov_y_degrees), static_cast<float>(width) / static_cast<float>(height),
                                         c.near_clip, c.far_clip);
  proj[1][1] *= -1.0f;
  const glm::vec4 clip = proj * glm::lookAtRH(c.position, c.target, c.up) * glm::vec4(p, 1.0f);
  return (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(static_cast<float>(width), static_cast<float>(height));
}

// The mouth from the front and a little above, as the golden cases see it.
scene::Camera mouth_camera() {
  scene::Camera camera;
  camera.position = {0, 680, 480};
  camera.target = {0, 665, 100};
  camera.fov_y_degrees = 25;
  return camera;
}

render::Lighting unlit(const head::HeadGeometry& head) {
  return {{}, std::vector<scene::Material>(head.objects.size()), {}};
}

// The real head on this machine's device; skips without ../shared's data or a device.
class MotionVectors : public ::testing::Test {
 protected:
  void SetUp() override {
    SPEECHFACE_REQUIRE_SHARED_DATA(shared);
    data = shared;
    std::string why;
    ctx = testing::try_create<vk::Context>(&why);
    SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  }
  static scene::RenderSettings sized(int width, int height) {
    scene::RenderSettings settings;
    settings.width = width;
    settings.height = height;
    return settings;
  }
  fs::path data;
  std::unique_ptr<vk::Context> ctx;
};

TEST_F(MotionVectors, MatchTheScreenMotionOfTrackedJawVertices) {
  const head::HeadGeometry head = head::head_from_rig(testing::makehuman_head_rig(data), 2);
  const scene::RenderSettings settings = sized(320, 240);
  render::HeadRenderer renderer(*ctx, head, settings, {"Z", "motion"});
  const scene::Camera camera = mouth_camera();

  // The jaw opens at 0.04 rad (2.3 degrees) a frame.
  scene::FaceState before, now;
  before.weights = now.weights = {0.3f, 0.0f};
  before.jaw_radians = 0.10f;
  now.jaw_radians = 0.14f;
  const std::vector<glm::vec3> p0 = renderer.deform(before), p1 = renderer.deform(now);
  const render::Image image = renderer.render(camera, unlit(head), now, &before);
  const int z = image.channel_index("Z"), mx = image.channel_index("motion.X"), my = image.channel_index("motion.Y");
  ASSERT_GE(mx, 0);
  const glm::mat4 view = glm::lookAtRH(camera.position, camera.target, camera.up);

  int tracked = 0;
  double worst = 0.0, largest = 0.0;
  for (size_t v = 0; v < p1.size(); ++v) {
    const glm::vec2 a = pixel_of(camera, p0[v], settings.width, settings.height);
    const glm::vec2 b = pixel_of(camera, p1[v], settings.width, settings.height);
    const glm::vec2 expected(b.x - a.x, a.y - b.y);  // x right, y up
    if (glm::length(expected) < 1.0f) continue;     // the jaw's vertices, not the skull's
    const int x = static_cast<int>(b.x), y = static_cast<int>(b.y);
    if (x < 0 || y < 0 || x >= settings.width || y >= settings.height) continue;
    // Only where the vertex is what the pixel shows (not hidden behind the lips).
    const float depth = -(view * glm::vec4(p1[v], 1.0f)).z;
    if (std::abs(image.at(x, y, z) - depth) > 0.3f) continue;
    const glm::vec2 got(image.at(x, y, mx), image.at(x, y, my));
    worst = std::max(worst, static_cast<double>(glm::length(got - expected)));
    largest = std::max(largest, static_cast<double>(glm::length(expected)));
    ++tracked;
  }
  EXPECT_GT(tracked, 200);
  EXPECT_GT(largest, 3.0) << "the test needs motion of a few pixels";
  EXPECT_LT(worst, 0.1) << "pixels, over " << tracked << " tracked vertices";
}

TEST_F(MotionVectors, AreZeroWithoutAPreviousFrame) {
  const head::HeadGeometry head = head::head_from_rig(testing::makehuman_head_rig(data), 1);
  render::HeadRenderer renderer(*ctx, head, sized(64, 48), {"motion", "id"});
  scene::FaceState face;
  face.jaw_radians = 0.2f;
  const render::Image image = renderer.render(mouth_camera(), unlit(head), face);
  ASSERT_EQ(image.channels, (std::vector<std::string>{"motion.X", "motion.Y", "id"}));
  int covered = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      EXPECT_EQ(image.at(x, y, 0), 0.0f);
      covered += image.at(x, y, 2) > 0.0f;
    }
  EXPECT_GT(covered, 100);
}

// The jaw opens 20 degrees a frame at 10 fps; frame 1 with a full shutter and 4 samples.
TEST(MotionBlur, TheBeautyIsTheShutterMeanOfSubFrameRenders) {
  SPEECHFACE_REQUIRE_SHARED_DATA(data);
  std::string why;
  auto ctx = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(ctx, "no Vulkan device: " << why);
  testing::TempDir dir;
  const head::Rig rig = testing::makehuman_head_rig(data);
  head::write_rig(dir.path() / "rig", rig);
  std::ofstream(dir.path() / "jaw.json")
      << R"({"format": "speechface-anim", "version": 1, "fps": 10, "components": 2, "frames": [)"
      << R"({"weights": [0.3, 0.0], "jaw_degrees": 0}, {"weights": [0.3, 0.0], "jaw_degrees": 20},)"
      << R"({"weights": [0.3, 0.0], "jaw_degrees": 40}]})";
  const std::string common = std::string("[output]\nfolder = \"OUT\"\nwidth = 160\nheight = 120\nfps = 10\n") +
                             "aovs = [\"id\", \"beauty\"]\nfirst_frame = 1\nlast_frame = 1\n" + kCamera +
                             "[[light]]\ntype = \"directional\"\ndirection = [-0.6, 0.55, 0.8]\nintensity = 1.3\n"
                             "[head]\nrig = \"rig/rig.json\"\n[animation]\nfile = \"jaw.json\"\n"
                             "[render]\nsubdivision = 1\nsamples = 4\n";
  auto render_scene = [&](const std::string& name, const std::string& extra) {
    std::string text = common + extra;
    text.replace(text.find("OUT"), 3, name);
    std::ofstream(dir.path() / (name + ".toml")) << text;
    render::RenderJobOptions options;
    options.quiet = true;
    render::run_render_job(scene::load_scene(dir.path() / (name + ".toml")), options);
    return render::read_image(dir.path() / name / "frame_0001.exr");
  };
  const render::Image sharp = render_scene("sharp", "");
  const render::Image blurred = render_scene("blurred", "motion_blur = 1.0\nmotion_blur_samples = 4\n");

  // The reference, made here: the frame at t = 0.1 s spans 0.05..0.15 s; four renders at
  // the centres of its quarters, averaged (jaw 20 degrees a frame: 200 degrees a second).
  const scene::Scene sharp_scene = scene::load_scene(dir.path() / "sharp.toml");
  const head::HeadGeometry head = head::head_from_rig(rig, 1);
  render::HeadRenderer renderer(*ctx, head, sharp_scene.render, {"beauty"});
  const render::Lighting light{sharp_scene.lights, scene::materials_for(head.objects, sharp_scene.head), {}};
  std::vector<double> mean(static_cast<size_t>(160 * 120 * 4), 0.0);
  for (int k = 0; k < 4; ++k) {
    const double t = 0.05 + 0.1 * (k + 0.5) / 4.0;
    scene::FaceState face;
    face.weights = {0.3f, 0.0f};
    face.jaw_radians = static_cast<float>(glm::radians(200.0 * t));
    const render::Image sub = renderer.render(sharp_scene.camera, light, face);
    for (size_t i = 0; i < mean.size(); ++i) mean[i] += sub.pixels[i] / 4.0;
  }
  const int r = blurred.channel_index("R"), id = blurred.channel_index("id");
  int moved = 0;
  double worst = 0.0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      for (int c = 0; c < 4; ++c) {
        const double want = mean[(static_cast<size_t>(y) * 160 + x) * 4 + c];
        worst = std::max(worst, std::abs(blurred.at(x, y, r + c) - want));
      }
      if (std::abs(blurred.at(x, y, r) - sharp.at(x, y, r)) > 0.02f) ++moved;
      // The other AOVs are the frame's own, unblurred.
      ASSERT_EQ(blurred.at(x, y, id), sharp.at(x, y, id));
    }
  EXPECT_LT(worst, 2e-3) << "the beauty is the mean of the shutter's sub-frames (half floats)";
  EXPECT_GT(moved, 50) << "the moving jaw's edges blur";
}

// Renders a 64x48 still of the rig in dir/rig with these extra [output] lines into
// dir/NAME/ and returns its frame.
fs::path render_still(const fs::path& dir, const std::string& name, const std::string& output_lines) {
  std::ofstream(dir / (name + ".toml")) << "[output]\nfolder = \"" << name << "\"\nwidth = 64\nheight = 48\n"
                                        << output_lines << kCamera
                                        << "[head]\nrig = \"rig/rig.json\"\n[render]\nsubdivision = 1\n";
  render::RenderJobOptions options;
  options.quiet = true;
  render::run_render_job(scene::load_scene(dir / (name + ".toml")), options);
  return dir / name / "frame_0000.exr";
}

// [output] channel_names = "blender": the same pixels under Blender's multilayer names,
// the Cryptomatte layers within the view layer (their metadata key follows the name).
TEST_F(ChannelNames, BlenderNamesCarryTheSamePixels) {
  auto render_scene = [&](const std::string& style) {
    return render_still(dir.path(), style,
                        "channel_names = \"" + style +
                            "\"\naovs = [\"beauty\", \"Z\", \"N\", \"albedo\", \"id\", \"cryptomatte\", \"motion\"]\n");
  };
  const render::Image ours = render::read_image(render_scene("speechface"));
  const fs::path blender_file = render_scene("blender");
  const render::Image blender = render::read_image(blender_file);
  ASSERT_EQ(ours.channels.size(), blender.channels.size());
  const std::map<std::string, std::string> expected = {
      {"R", "ViewLayer.Combined.R"},  {"A", "ViewLayer.Combined.A"},        {"Z", "ViewLayer.Depth.Z"},
      {"N.Y", "ViewLayer.Normal.Y"},  {"albedo.B", "ViewLayer.DiffCol.B"}, {"id", "ViewLayer.IndexOB.X"},
      {"motion.X", "ViewLayer.Vector.X"}, {"CryptoObject01.G", "ViewLayer.CryptoObject01.G"}};
  for (const auto& [mine, theirs] : expected) {
    const int a = ours.channel_index(mine), b = blender.channel_index(theirs);
    ASSERT_GE(a, 0) << mine;
    ASSERT_GE(b, 0) << theirs;
    for (int y = 0; y < ours.height; ++y)
      for (int x = 0; x < ours.width; ++x) ASSERT_EQ(ours.at(x, y, a), blender.at(x, y, b)) << theirs;
  }
  auto in = OIIO::ImageInput::open(blender_file.string());
  ASSERT_TRUE(in);
  bool found = false;
  for (const OIIO::ParamValue& p : in->spec().extra_attribs)
    if (p.name().string().rfind("cryptomatte/", 0) == 0 && p.get_string() == "ViewLayer.CryptoObject") found = true;
  EXPECT_TRUE(found) << "cryptomatte/<key>/name = ViewLayer.CryptoObject";
  EXPECT_EQ(in->spec().alpha_channel, blender.channel_index("ViewLayer.Combined.A"));
}

// [output] layout = "multipart": one part per AOV group, named as the scene names it, with
// the same pixels and every part carrying the frame's metadata.
TEST_F(ChannelNames, MultipartHasOnePartPerGroup) {
  const std::vector<std::string> aovs = {"id", "beauty", "cryptomatte", "motion"};
  auto render_scene = [&](const std::string& layout) {
    return render_still(dir.path(), layout,
                        "layout = \"" + layout + "\"\naovs = [\"id\", \"beauty\", \"cryptomatte\", \"motion\"]\n");
  };
  const render::Image single = render::read_image(render_scene("single"));
  auto in = OIIO::ImageInput::open(render_scene("multipart").string());
  ASSERT_TRUE(in) << OIIO::geterror();
  size_t channels = 0;
  for (int part = 0; part < static_cast<int>(aovs.size()); ++part) {
    ASSERT_TRUE(in->seek_subimage(part, 0)) << "part " << part;
    const OIIO::ImageSpec& spec = in->spec();
    EXPECT_EQ(spec.get_string_attribute("oiio:subimagename"), aovs[static_cast<size_t>(part)]);
    EXPECT_FALSE(spec.get_string_attribute("speechface:objects").empty());
    std::vector<float> pixels(static_cast<size_t>(64 * 48 * spec.nchannels));
    ASSERT_TRUE(in->read_image(part, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    for (int c = 0; c < spec.nchannels; ++c) {
      const int k = single.channel_index(spec.channelnames[static_cast<size_t>(c)]);
      ASSERT_GE(k, 0) << spec.channelnames[static_cast<size_t>(c)];
      for (int i = 0; i < 64 * 48; ++i)
        ASSERT_EQ(pixels[static_cast<size_t>(i * spec.nchannels + c)], single.at(i % 64, i / 64, k));
    }
    channels += static_cast<size_t>(spec.nchannels);
  }
  EXPECT_FALSE(in->seek_subimage(static_cast<int>(aovs.size()), 0)) << "one part per group, no more";
  EXPECT_EQ(channels, single.channels.size());
}

// [output] preview: the job pipes each frame's sRGB beauty to ffmpeg; the movie has every
// frame, and a decoded frame looks like its EXR (H.264 at crf 18: a few levels off).
TEST_F(Preview, TheMovieHoldsEveryFrameAsRendered) {
  std::ofstream(dir.path() / "jaw.json")
      << R"({"format": "speechface-anim", "version": 1, "fps": 10, "components": 2, "frames": [)"
      << R"({"weights": [0.3, 0.0], "jaw_degrees": 0}, {"weights": [0.3, 0.0], "jaw_degrees": 25}]})";
  const fs::path frame = render_still(dir.path(), "movie",
                                      "fps = 10\nlast_frame = 5\npreview = \"movie.mp4\"\n"
                                      "[animation]\nfile = \"jaw.json\"\n");
  std::string probe_out;
  ASSERT_EQ(run_program_output({"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                "stream=codec_name,width,height,nb_read_frames", "-of", "csv=p=0",
                                (dir.path() / "movie.mp4").string()},
                               &probe_out),
            0);
  EXPECT_EQ(probe_out, "h264,64,48,6\n");
  std::string rgb;
  ASSERT_EQ(run_program_output({"ffmpeg", "-v", "error", "-i", (dir.path() / "movie.mp4").string(), "-f", "rawvideo",
                                "-pix_fmt", "rgb24", "-frames:v", "1", "-"},
                               &rgb),
            0);
  ASSERT_EQ(rgb.size(), 64u * 48u * 3u);
  const render::Image first = render::read_image(frame);
  double error = 0.0;
  const int r = first.channel_index("R");
  for (int i = 0; i < 64 * 48; ++i)
    for (int c = 0; c < 3; ++c)
      error += std::abs(static_cast<int>(static_cast<unsigned char>(rgb[static_cast<size_t>(3 * i + c)])) -
                        static_cast<int>(render::srgb8(first.at(i % 64, i / 64, r + c))));
  EXPECT_LT(error / (64 * 48 * 3), 4.0) << "mean 8-bit levels between the movie's first frame and its EXR";

  // A preview that cannot be made (its folder would be a file) fails the job and names it.
  try {
    render_still(dir.path(), "nowhere", "preview = \"movie.mp4/inner.mp4\"\n");
    ADD_FAILURE() << "a preview inside a file must fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("movie.mp4"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_regular_file(dir.path() / "movie.mp4"));
}

// [output] contact_sheet: every 2nd frame, cropped to the box the id AOV covers (plus a
// margin), 32 px tiles, 2 across; the same from a resumed render; none for an excerpt.
TEST_F(ContactSheet, TilesEveryNthFrameCroppedToTheHead) {
  std::ofstream(dir.path() / "jaw.json")
      << R"({"format": "speechface-anim", "version": 1, "fps": 10, "components": 2, "frames": [)"
      << R"({"weights": [0.3, 0.0], "jaw_degrees": 0}, {"weights": [0.3, 0.0], "jaw_degrees": 25}]})";
  const std::string lines = "fps = 10\nlast_frame = 5\naovs = [\"beauty\", \"id\"]\ncontact_sheet = \"sheet.png\"\n"
                            "contact_sheet_every = 2\ncontact_sheet_columns = 2\ncontact_sheet_tile_width = 32\n"
                            "[animation]\nfile = \"jaw.json\"\n";
  render_still(dir.path(), "sheet", lines);
  const fs::path sheet = dir.path() / "sheet.png";
  ASSERT_TRUE(fs::is_regular_file(sheet));
  // The box the head covers in frames 0, 2 and 4, and the tile size it gives.
  int x0 = 64, y0 = 48, x1 = -1, y1 = -1;
  std::vector<render::Image> kept;
  for (int f : {0, 2, 4}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.exr", f);
    kept.push_back(render::read_image(dir.path() / "sheet" / name));
    const render::Image& im = kept.back();
    const int id = im.channel_index("id");
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        if (im.at(x, y, id) > 0) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
  ASSERT_GE(x1, x0) << "the head is in the frames";
  const int margin = static_cast<int>(std::lround(0.06 * std::max(x1 - x0 + 1, y1 - y0 + 1)));
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin), x1 = std::min(63, x1 + margin), y1 = std::min(47, y1 + margin);
  const int tile_h = static_cast<int>(std::lround(32.0 * (y1 - y0 + 1) / (x1 - x0 + 1)));
  OIIO::ImageBuf png(sheet.string());
  ASSERT_TRUE(png.read()) << png.geterror();
  EXPECT_EQ(png.spec().width, 64);
  EXPECT_EQ(png.spec().height, 2 * tile_h) << "three tiles in rows of two";
  EXPECT_EQ(png.spec().nchannels, 3);
  // Each tile's mean colour is its frame's crop's, in 8-bit sRGB.
  for (int t = 0; t < 3; ++t) {
    const render::Image& im = kept[static_cast<size_t>(t)];
    const int r = im.channel_index("R");
    for (int c = 0; c < 3; ++c) {
      double want = 0, got = 0;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) want += render::srgb8(im.at(x, y, r + c));
      want /= (x1 - x0 + 1) * (y1 - y0 + 1);
      for (int y = 0; y < tile_h; ++y)
        for (int x = 0; x < 32; ++x) {
          float px[3];
          png.getpixel((t % 2) * 32 + x, (t / 2) * tile_h + y, px, 3);
          got += px[c] * 255.0;
        }
      got /= 32 * tile_h;
      EXPECT_NEAR(got, want, 4.0) << "tile " << t << " channel " << c;
    }
  }
  float empty[3];
  png.getpixel(48, tile_h + tile_h / 2, empty, 3);
  EXPECT_EQ(empty[0] + empty[1] + empty[2], 0.0f) << "the fourth place is black";

  // Resumed (every frame on disk): the same sheet, byte for byte.
  const std::string first = read_file(sheet, "the contact sheet");
  render::RenderJobOptions resume;
  resume.quiet = true;
  resume.resume = true;
  render::run_render_job(scene::load_scene(dir.path() / "sheet.toml"), resume);
  EXPECT_TRUE(read_file(sheet, "the contact sheet") == first) << "a resumed job's sheet differs";
  // An excerpt makes none.
  fs::remove(sheet);
  render::RenderJobOptions part;
  part.quiet = true;
  part.first_frame = 1, part.last_frame = 2;
  render::run_render_job(scene::load_scene(dir.path() / "sheet.toml"), part);
  EXPECT_FALSE(fs::exists(sheet));
}

}  // namespace
}  // namespace speechface
