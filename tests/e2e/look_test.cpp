// Issue 32's measures of the default head's close-up look, on make demo's sentence (its speech
// and script, the shipped model and head, the demo scene's camera and lights at half size):
// the upper incisors in the middle of the open mouth, the teeth lit like teeth, the mouth
// opening symmetric, and the neck one clean region at the bottom of every frame. Measured
// on the id AOV and the beauty, through the product's own parts (pipeline/, render/).
#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>

#include "head/head_loader.h"
#include "pipeline/animate.h"
#include "pipeline/model_folder.h"
#include "pipeline/script.h"
#include "render/render_job.h"
#include "scene/animation.h"
#include "scene/materials.h"
#include "scene/scene_file.h"
#include "testing.h"

namespace speechface {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = SPEECHFACE_SOURCE_DIR;
constexpr int kWidth = 640, kHeight = 360;

struct Frame {
  std::vector<float> id, luminance;
  float at(int x, int y) const { return id[static_cast<size_t>(y) * kWidth + static_cast<size_t>(x)]; }
};

Frame read_frame(const fs::path& exr) {
  OIIO::ImageBuf image(exr.string());
  if (!image.read()) throw Error("cannot read " + exr.string());
  const int id = image.spec().channelindex("id"), r = image.spec().channelindex("R");
  if (id < 0 || r < 0) throw Error(exr.string() + ": no id or beauty");
  Frame f;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      f.id.push_back(image.getchannel(x, y, 0, id));
      f.luminance.push_back(0.2126f * image.getchannel(x, y, 0, r) + 0.7152f * image.getchannel(x, y, 0, r + 1) +
                            0.0722f * image.getchannel(x, y, 0, r + 2));
    }
  return f;
}

// The shipped head's object ids (index + 1, as the id AOV has them) whose object `pick` takes.
std::set<float> object_ids(const std::function<bool(const std::string& object)>& pick) {
  const head::HeadGeometry head = head::load_head(kSource / "assets/head/rig/rig.json", 0);
  std::set<float> out;
  for (size_t o = 0; o < head.objects.size(); ++o)
    if (pick(head.objects[o])) out.insert(static_cast<float>(o + 1));
  return out;
}

// Renders `scene` at the tests' size into `folder`, beauty and id only, no preview or sheet.
void render_small(scene::Scene& scene, const fs::path& folder) {
  scene.output.preview.clear();
  scene.output.contact_sheet.clear();
  scene.output.folder = folder;
  scene.output.aovs = {"beauty", "id"};
  scene.render.width = kWidth;
  scene.render.height = kHeight;
  render::RenderJobOptions job;
  job.quiet = true;
  render::run_render_job(scene, job);
}

// make demo's speech animated with its script (so the frames' phones are known), the demo
// scene rendered from it at half size: once for the suite.
class DemoLook : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string why;
    if (!testing::try_create<vk::Context>(&why)) {
      skip_ = "no Vulkan device: " + why;
      return;
    }
    dir_ = new testing::TempDir;
    const std::string sentence =
        "Speech goes in, and a talking face comes out. Map the mouth, open the jaw, and close the lips.";
    const fs::path wav = dir_->path() / "speech.wav";
    if (std::system(("espeak-ng -v en-us -s 140 -w '" + wav.string() + "' '" + sentence + "'").c_str()) != 0) {
      skip_ = "espeak-ng failed";
      return;
    }
    pipeline::AnimateOptions options;
    options.script_phones = pipeline::phones_of_text(sentence, "en", pipeline::kDefaultWordPauses);
    options.script_words = pipeline::script_words(sentence);
    const pipeline::AnimationResult result = pipeline::animate_file(wav, pipeline::load_model(kSource / "assets/model"), options);
    scene::write_animation_json(dir_->path() / "anim.json", result.animation);
    // Each video frame's phone: the debug track's (100 Hz) at the frame's time.
    const size_t frames = result.animation.frames.size();
    for (size_t n = 0; n < frames; ++n) {
      const size_t t = std::min(result.synthesis.track.size() - 1,
                                static_cast<size_t>(std::lround(static_cast<double>(n) / result.animation.fps * result.frame_rate)));
      std::string phone = result.synthesis.track[t].phone;
      for (char& c : phone) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      phone_.push_back(phone);
    }
    scene_ = new scene::Scene(scene::load_scene(kSource / "scenes/demo.toml"));
    scene_->animation.audio.clear();
    scene_->animation.file = dir_->path() / "anim.json";
    render_small(*scene_, dir_->path() / "frames");
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete dir_;
  }
  void SetUp() override { SPEECHFACE_REQUIRE(skip_.empty(), skip_); }
  // The issue's measures, each on the same render (one test: the set-up costs a minute).
  void incisors_and_teeth_light();
  void symmetric_opening();
  void clean_neck();

  static Frame frame(int n) { return read_frame(dir_->path() / "frames" / scene::frame_file_name(scene_->output.pattern, n)); }
  static std::vector<int> open_vowel_frames() {
    const std::set<std::string> open{"aa", "ae", "ah", "ao", "aw", "ay"};
    std::vector<int> out;
    for (size_t n = 0; n < phone_.size(); ++n)
      if (open.count(phone_[n])) out.push_back(static_cast<int>(n));
    return out;
  }

  static inline testing::TempDir* dir_ = nullptr;
  static inline scene::Scene* scene_ = nullptr;
  static inline std::vector<std::string> phone_;
  static inline std::string skip_;
};

void DemoLook::incisors_and_teeth_light() {
  const std::set<float> inner = object_ids([](const std::string& o) {
    const std::string k = scene::material_key(o);
    return k == "teeth" || k == "gums" || k == "tongue" || k == "palate";
  });
  const std::set<float> upper = object_ids([](const std::string& o) { return o == "teeth_upper"; });
  const std::set<float> teeth = object_ids([](const std::string& o) { return scene::material_key(o) == "teeth"; });
  const std::set<float> skin = object_ids([](const std::string& o) { return o == "skin"; });
  ASSERT_EQ(upper.size(), 1u);
  const std::vector<int> open = open_vowel_frames();
  ASSERT_GE(open.size(), 8u) << "the demo sentence has open vowels";
  int showing = 0;
  std::vector<float> teeth_lum, skin_lum;
  std::string report;
  for (int n : open) {
    const Frame f = frame(n);
    int x0 = kWidth, x1 = -1;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        if (inner.count(f.at(x, y))) x0 = std::min(x0, x), x1 = std::max(x1, x);
    int central = 0;
    const double third = (x1 - x0 + 1) / 3.0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const float id = f.at(x, y);
        if (upper.count(id) && x >= x0 + third && x <= x1 - third) ++central;
        if (teeth.count(id)) teeth_lum.push_back(f.luminance[static_cast<size_t>(y) * kWidth + static_cast<size_t>(x)]);
        if (skin.count(id)) skin_lum.push_back(f.luminance[static_cast<size_t>(y) * kWidth + static_cast<size_t>(x)]);
      }
    showing += central >= 3;
    report += " " + std::to_string(n) + ":" + phone_[static_cast<size_t>(n)] + "=" + std::to_string(central);
  }
  std::printf("upper incisor pixels in the mouth's central third, per open-vowel frame:%s\n", report.c_str());
  EXPECT_GE(2 * showing, static_cast<int>(open.size())) << showing << " of " << open.size() << " frames:" << report;
  ASSERT_FALSE(teeth_lum.empty());
  std::nth_element(teeth_lum.begin(), teeth_lum.begin() + static_cast<long>(teeth_lum.size() / 2), teeth_lum.end());
  std::nth_element(skin_lum.begin(), skin_lum.begin() + static_cast<long>(skin_lum.size() / 2), skin_lum.end());
  const double teeth_median = teeth_lum[teeth_lum.size() / 2], skin_median = skin_lum[skin_lum.size() / 2];
  std::printf("median luminance: teeth %.4f, skin %.4f (ratio %.2f)\n", teeth_median, skin_median, teeth_median / skin_median);
  EXPECT_GE(teeth_median, 0.6 * skin_median);
}

// The mouth's opening left and right of the face's midline, at the widest frames, seen from
// straight ahead (the demo's camera is 7 deg to the side, which foreshortens one half).
void DemoLook::symmetric_opening() {
  const std::set<float> inner = object_ids([](const std::string& o) {
    const std::string k = scene::material_key(o);
    return k == "teeth" || k == "gums" || k == "tongue" || k == "palate";
  });
  std::vector<std::pair<int, int>> by_opening;  // (inner pixels, frame)
  for (size_t n = 0; n < phone_.size(); ++n) {
    const Frame f = frame(static_cast<int>(n));
    int count = 0;
    for (float id : f.id) count += inner.count(id) > 0;
    by_opening.emplace_back(count, static_cast<int>(n));
  }
  std::sort(by_opening.rbegin(), by_opening.rend());
  scene::Scene front = *scene_;
  front.camera.position = glm::vec3(0.0f, 55.0f, 465.0f);
  front.output.folder = dir_->path() / "front";
  // The midline's column: where the mouth's origin (the rig's x = 0) projects.
  const float aspect = static_cast<float>(kWidth) / kHeight;
  const glm::mat4 view_proj = glm::perspective(glm::radians(front.camera.fov_y_degrees), aspect, 10.0f, 5000.0f) *
                              glm::lookAt(front.camera.position, front.camera.target, front.camera.up);
  const glm::vec4 c = view_proj * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  const double midline = (c.x / c.w * 0.5 + 0.5) * kWidth;
  std::string report;
  for (size_t k = 0; k < 3; ++k) {
    const int n = by_opening[k].second;
    render::RenderJobOptions job;
    job.quiet = true;
    job.first_frame = job.last_frame = n;
    render::run_render_job(front, job);
    const Frame f = read_frame(front.output.folder / scene::frame_file_name(front.output.pattern, n));
    double left = 0, right = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        if (inner.count(f.at(x, y))) (x + 0.5 < midline ? left : right) += 1;
    report += " frame " + std::to_string(n) + ": " + std::to_string(static_cast<int>(left)) + " | " +
              std::to_string(static_cast<int>(right));
    EXPECT_GT(left + right, 50) << "frame " << n << " is not open";
    EXPECT_LE(std::abs(left - right), 0.2 * std::max(left, right)) << "frame " << n << ": left " << left << ", right " << right;
  }
  std::printf("inner-mouth pixels left | right of the midline (column %.1f):%s\n", midline, report.c_str());
}

// No spikes at the neck's cut: on every frame, the head's pixels in the bottom 15 % of the
// frame are one connected region (4-neighbours).
void DemoLook::clean_neck() {
  const int top = kHeight - kHeight * 15 / 100;
  for (size_t n = 0; n < phone_.size(); ++n) {
    const Frame f = frame(static_cast<int>(n));
    std::vector<int> label(static_cast<size_t>(kWidth) * kHeight, 0);
    int regions = 0;
    for (int y = top; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        if (f.at(x, y) <= 0.0f || label[static_cast<size_t>(y) * kWidth + static_cast<size_t>(x)]) continue;
        ++regions;
        std::vector<std::pair<int, int>> stack{{x, y}};
        label[static_cast<size_t>(y) * kWidth + static_cast<size_t>(x)] = regions;
        while (!stack.empty()) {
          const auto [px, py] = stack.back();
          stack.pop_back();
          for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
            const int qx = px + dx, qy = py + dy;
            if (qx < 0 || qx >= kWidth || qy < top || qy >= kHeight) continue;
            int& l = label[static_cast<size_t>(qy) * kWidth + static_cast<size_t>(qx)];
            if (l || f.at(qx, qy) <= 0.0f) continue;
            l = regions;
            stack.emplace_back(qx, qy);
          }
        }
      }
    EXPECT_EQ(regions, 1) << "frame " << n << ": " << regions << " separate head regions in the bottom 15 %";
  }
}

// One test for the three measures: each would repeat the suite's set-up (animate and render
// make demo's 150 frames) in its own process under ctest.
TEST_F(DemoLook, TheCloseUpHoldsIncisorsTeethLightSymmetryAndACleanNeck) {
  {
    SCOPED_TRACE("upper incisors and the teeth's light");
    incisors_and_teeth_light();
  }
  {
    SCOPED_TRACE("a symmetric opening");
    symmetric_opening();
  }
  {
    SCOPED_TRACE("the neck");
    clean_neck();
  }
}

// The upper lids shadow the eyes under them at the close-up: the key light alone, its shadow
// on and off, the head at rest; an eye pixel is in shadow where the key's shadow takes a
// third or more of its light. The lids lie within a fraction of a millimetre of the
// eyeballs, so a lookup offset along the normal (which the skin needs) lifts the eyeball's
// points out of the lid's shadow: the eyes take none (lighting.glsl).
TEST(CloseUpLook, TheUpperLidsShadowTheEyesUnderThem) {
  std::string why;
  SPEECHFACE_REQUIRE(testing::try_create<vk::Context>(&why), "no Vulkan device: " << why);
  testing::TempDir dir;
  std::map<bool, Frame> frames;
  for (const bool shadow : {true, false}) {
    scene::Scene scene = scene::load_scene(kSource / "scenes/closeup.toml");
    scene.lights.resize(1);  // the key
    scene.lights[0].shadow = shadow;
    scene.animation.file.clear();  // a still: the head at rest
    scene.animation.audio.clear();
    render_small(scene, dir.path() / (shadow ? "on" : "off"));
    frames[shadow] = read_frame(scene.output.folder / scene::frame_file_name(scene.output.pattern, 0));
  }
  for (const std::string eye : {"eye_left", "eye_right"}) {
    const std::set<float> ids = object_ids([&](const std::string& o) { return o == eye; });
    ASSERT_EQ(ids.size(), 1u) << eye;
    const float id = *ids.begin();
    // In each column, the eye's top three pixels: those just under the upper lid.
    size_t pixels = 0, shadowed = 0;
    for (int x = 0; x < kWidth; ++x) {
      int under_lid = 0;
      for (int y = 0; y < kHeight && under_lid < 3; ++y) {
        const size_t i = static_cast<size_t>(y) * kWidth + static_cast<size_t>(x);
        if (frames[true].id[i] != id || frames[false].id[i] != id || frames[false].luminance[i] < 0.02f) continue;
        ++under_lid;
        ++pixels;
        if (frames[true].luminance[i] < 0.67f * frames[false].luminance[i]) ++shadowed;
      }
    }
    ASSERT_GT(pixels, 60u) << eye << " is not in the close-up's frame";
    const double share = static_cast<double>(shadowed) / static_cast<double>(pixels);
    std::printf("%s: %zu pixels, %.3f in the lid's shadow\n", eye.c_str(), pixels, share);
    // 0.64 and 0.40 with the skin's offset on the eyes too (the lids' shadow lifted off them), 0.85 and
    // 0.78 without it: the key from the upper left shades nearly the whole band under each lid.
    EXPECT_GT(share, 0.7) << eye << ": its upper lid casts too little shadow on it";
  }
}

}  // namespace
}  // namespace speechface
