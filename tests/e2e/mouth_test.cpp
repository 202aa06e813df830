// End to end, as a user runs it: a generated utterance (espeak-ng speech whose phone times
// are known) -> `speechface animate` with the shipped model -> `speechface render` of 10
// frames at low resolution with the default head -> EXRs. Then the rendered pictures must
// show what the speech says: the mouth open on open vowels, closed on bilabials (p, b, m),
// measured on the rendered object ids (teeth and tongue show only through an open mouth);
// and the frames must match their golden images (tests/e2e/mouth/ref, tools/bless-goldens).
#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

#include "corpus/generate.h"
#include "golden.h"
#include "head/head_loader.h"
#include "render/render_job.h"
#include "scene/materials.h"
#include "scene/scene.h"
#include "scene/scene_file.h"
#include "testing.h"

namespace speechface {
namespace fs = std::filesystem;
namespace {

const fs::path kSource = SPEECHFACE_SOURCE_DIR;
const fs::path kCase = kSource / "tests" / "e2e" / "mouth";
constexpr double kFps = 25.0;

// The model's own training speaker (assets/model: corpus seed 1), saying words it has
// not trained on in a sentence: in-domain speech, unseen content.
constexpr const char* kText = "Bob and mama pop a map";

int run(const std::string& command) {
  const int rc = std::system((command + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct Shot {
  int frame;
  bool closed;  // bilabial (expected closed) or open vowel (expected open)
  std::string phone;
};

// Spearman's rank correlation (no ties expected in real measurements; ties get the mean).
double rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ranks = [](const std::vector<double>& v) {
    std::vector<double> r(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      double below = 0, equal = 0;
      for (double x : v) below += x < v[i], equal += x == v[i];
      r[i] = below + (equal + 1) / 2;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size()), mean = (n + 1) / 2;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i)
    sab += (ra[i] - mean) * (rb[i] - mean), saa += (ra[i] - mean) * (ra[i] - mean), sbb += (rb[i] - mean) * (rb[i] - mean);
  return sab / std::sqrt(saa * sbb);
}

// Mid-points of bilabials and of open vowels, as video frames; 5 of each, spread over
// the utterance, never two on one frame.
std::vector<Shot> pick_shots(const std::vector<corpus::TimedPhone>& phones) {
  const std::set<std::string> bilabial{"P", "B", "M"}, open{"AA", "AE", "AH", "AO", "AW", "AY"};
  std::vector<Shot> closed, opened;
  for (const corpus::TimedPhone& p : phones) {
    const bool is_closed = bilabial.count(p.phone) > 0;
    if (!is_closed && open.count(p.phone) == 0) continue;
    const double mid = 0.5 * static_cast<double>(p.start + p.end) / corpus::kCorpusSampleRate;
    (is_closed ? closed : opened).push_back({static_cast<int>(std::lround(mid * kFps)), is_closed, p.phone});
  }
  std::vector<Shot> out;
  for (auto* list : {&closed, &opened})
    for (size_t i = 0; i < list->size() && i < 5; ++i) out.push_back((*list)[i * list->size() / std::min<size_t>(5, list->size())]);
  std::sort(out.begin(), out.end(), [](const Shot& a, const Shot& b) { return a.frame < b.frame; });
  out.erase(std::unique(out.begin(), out.end(), [](const Shot& a, const Shot& b) { return a.frame == b.frame; }),
            out.end());
  return out;
}

// Pixels showing teeth, tongue or palate: only an open mouth lets the camera see them.
int inner_mouth_pixels(const fs::path& exr, const std::set<float>& inner_ids) {
  OIIO::ImageBuf image(exr.string());
  if (!image.read()) throw Error("cannot read " + exr.string());
  const int id = image.spec().channelindex("id");
  if (id < 0) throw Error(exr.string() + ": no id channel");
  int count = 0;
  for (OIIO::ImageBuf::ConstIterator<float> p(image); !p.done(); ++p) count += inner_ids.count(p[id]) > 0;
  return count;
}

TEST(EndToEnd, TheRenderedMouthOpensOnVowelsAndClosesOnBilabials) {
  std::string why;
  std::unique_ptr<vk::Context> probe = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(probe, "no Vulkan device: " << why);
  probe.reset();

  testing::TempDir dir;
  const corpus::SyntheticSpeaker speaker = corpus::make_synthetic_speaker(corpus::Language::english, 1);
  const corpus::GeneratedUtterance utt = corpus::generate_utterance(corpus::Language::english, kText, speaker, 7);
  corpus::write_wav(dir.path() / "speech.wav", utt.samples, corpus::kCorpusSampleRate);

  const std::string exe = SPEECHFACE_EXE;
  // The references were rendered from the unadapted recognition; this test is about the
  // chain from a state path to pixels, so it pins that path (adaptation has its own tests
  // and benchmark). With --adapt on the semantic checks below hold as well (checked
  // 2026-12-16); only the goldens differ. The face follows the best path alone (posterior
  // scale 0) for the same reason; with the default blend the checks hold too (checked
  // 2026-12-22). Blinks and gaze shifts are off as well: the mouth is under test (the eyes
  // have TheLidsCoverTheEyesWhenTheyBlink). The phone loop, not PocketSphinx's words (the
  // English default since issue 34), for the same reason: the references are the phone
  // loop's. Since the model has many voices' HMMs (issue 34), the phone loop that hears
  // this voice is theirs, its states placed by the own HMMs (re-blessed 2026-12-24: the
  // closed AH of frame 38 went from 136 to 50 px, every open vowel opens as far or further).
  ASSERT_EQ(run(exe + " animate " + (dir.path() / "speech.wav").string() + " --model " + (kSource / "assets/model").string() +
                " --recognizer phones --adapt off --posterior-scale 0 --no-eyes --no-brows --fps 25 --out " +
                (dir.path() / "anim.json").string()),
            0);

  std::vector<Shot> shots = pick_shots(utt.phones);
  ASSERT_GE(shots.size(), 8u) << "the sentence should give 5 bilabials and 5 open vowels";
  // And one frame of the leading silence: the face at rest, whose lips may be parted a little.
  const int rest_frame = static_cast<int>(0.5 * static_cast<double>(utt.phones.front().end) / corpus::kCorpusSampleRate * kFps);
  shots.insert(shots.begin(), {rest_frame, true, "sil"});
  std::ofstream(dir.path() / "scene.toml") << R"([output]
folder = "frames"
width = 96
height = 72
fps = 25
aovs = ["beauty", "id"]
[camera]
position = [0, 0, 170]
target = [0, -2, 0]
fov = 25
[[light]]
type = "directional"
direction = [-0.4, 0.4, 0.8]
intensity = 1.2
[head]
rig = ")" << (kSource / "assets/head/rig/rig.json").string() << R"("
[animation]
file = "anim.json"
[render]
subdivision = 1
samples = 1
)";
  for (const Shot& s : shots)
    ASSERT_EQ(run(exe + " render " + (dir.path() / "scene.toml").string() + " --frames " + std::to_string(s.frame)), 0)
        << "frame " << s.frame;

  const head::HeadGeometry head = head::load_head(kSource / "assets/head/rig/rig.json", 0);
  std::set<float> inner_ids;
  for (size_t i = 0; i < head.objects.size(); ++i) {
    const std::string kind = scene::material_key(head.objects[i]);
    if (kind == "teeth" || kind == "tongue" || kind == "palate") inner_ids.insert(static_cast<float>(i + 1));
  }
  ASSERT_FALSE(inner_ids.empty()) << "the default head has no teeth or tongue";

  // The truth: the generator's lip gap (upper to lower lip marker) at each shot's time.
  const int upper = utt.markers.marker_index("lip_upper"), lower = utt.markers.marker_index("lip_lower");
  ASSERT_GE(upper, 0);
  ASSERT_GE(lower, 0);
  std::vector<double> rendered_opening, true_gap, closed, open;
  std::string report;
  double rest = 0;
  for (const Shot& s : shots) {
    const fs::path exr = dir.path() / "frames" / scene::frame_file_name(scene::OutputSettings{}.pattern, s.frame);
    ASSERT_TRUE(fs::exists(exr)) << exr;
    const double pixels = inner_mouth_pixels(exr, inner_ids);
    const int m = std::clamp(static_cast<int>(std::lround(s.frame / kFps * utt.markers.rate)), 0, utt.markers.frames - 1);
    const double gap = (utt.markers.at(m, upper) - utt.markers.at(m, lower)).norm();
    report += "\n  frame " + std::to_string(s.frame) + " (" + s.phone + "): " + std::to_string(static_cast<int>(pixels)) +
              " px, true lip gap " + std::to_string(gap) + " mm";
    if (s.phone == "sil") {
      rest = pixels;
      continue;
    }
    rendered_opening.push_back(pixels);
    true_gap.push_back(gap);
    (s.closed ? closed : open).push_back(pixels);
  }
  std::printf("inner-mouth pixels per frame:%s\n", report.c_str());
  std::sort(closed.begin(), closed.end());
  std::sort(open.begin(), open.end());
  const double closed_median = closed[closed.size() / 2] - rest, open_median = open[open.size() / 2] - rest;
  // Lip sync on recognised (not forced) phones, smoothed by MLPG: most, not all, frames
  // agree, so medians and ranks are checked rather than every frame.
  EXPECT_GT(open_median, 20) << "open vowels should show teeth or tongue beyond the rest pose:" << report;
  EXPECT_LT(closed_median, 0.5 * open_median) << "bilabials should close the mouth:" << report;
  EXPECT_GT(rank_correlation(rendered_opening, true_gap), 0.5) << "the rendered mouth should follow the true lips:" << report;

  testing::expect_matches_goldens(dir.path() / "frames", kCase, "e2e_mouth");
}


// The demo's portrait: the whole head inside the frame, at rest and with the mouth fully
// open (the rig's PCA1 at its maximum, its jaw with it); only the neck may leave at the
// bottom. Measured on the id AOV at the demo's aspect ratio.
// The demo scene's camera and lights at a small size, rendering constant face states (no
// speech) with the given AOVs into `folder`.
scene::Scene demo_still(const fs::path& folder, int width, int height, std::vector<std::string> aovs) {
  scene::Scene scene = scene::load_scene(kSource / "scenes/demo.toml");
  scene.animation.audio.clear();
  scene.animation.file.clear();
  scene.output.preview.clear();  // a still: no movie, no contact sheet
  scene.output.contact_sheet.clear();
  scene.output.folder = folder;
  scene.render.width = width;
  scene.render.height = height;
  scene.output.aovs = std::move(aovs);
  scene.render.shadow_map_size = 256;
  return scene;
}

TEST(EndToEnd, TheDemoSceneFramesTheWholeHead) {
  std::string why;
  std::unique_ptr<vk::Context> probe = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(probe, "no Vulkan device: " << why);
  probe.reset();
  testing::TempDir dir;
  scene::Scene scene = demo_still(dir.path(), 160, 90, {"id"});
  const head::HeadGeometry head = head::load_head(scene.head.rig, 0);
  for (const bool open : {false, true}) {
    scene.animation.constant.weights.assign(static_cast<size_t>(head.components), 0.0f);
    if (open) scene.animation.constant.weights[0] = head.weight_max[0];
    scene.animation.constant.jaw_radians = head::jaw_radians_from_weights(head, scene.animation.constant.weights);
    render::RenderJobOptions job;
    job.quiet = true;
    // Each pose into its own folder: OIIO's image cache would hand back the first read of
    // a file name rewritten within the same second.
    scene.output.folder = dir.path() / (open ? "open" : "rest");
    render::run_render_job(scene, job);
    OIIO::ImageBuf image((scene.output.folder / scene::frame_file_name(scene.output.pattern, 0)).string());
    ASSERT_TRUE(image.read());
    const int id = image.spec().channelindex("id");
    ASSERT_GE(id, 0);
    int top = 0, left = 0, right = 0, head_pixels = 0;
    for (int y = 0; y < 90; ++y)
      for (int x = 0; x < 160; ++x) {
        const bool on_head = image.getchannel(x, y, 0, id) > 0.0f;
        head_pixels += on_head;
        top += on_head && y == 0, left += on_head && x == 0, right += on_head && x == 159;
      }
    EXPECT_GT(head_pixels, 160 * 90 / 8) << "the head is too small in the frame";
    EXPECT_EQ(top + left + right, 0) << (open ? "open" : "rest") << ": head pixels on the border: top " << top
                                     << ", left " << left << ", right " << right;
  }
}


// Blinks on the default head: with both lids shut (the rig's MakeHuman closure shapes at 1)
// the demo camera sees almost none of the eyes it sees with them open, and a gaze turned
// by 5 deg moves the iris (albedo) but not the eyeballs (id).
TEST(EndToEnd, TheLidsCoverTheEyesWhenTheyBlink) {
  std::string why;
  std::unique_ptr<vk::Context> probe = testing::try_create<vk::Context>(&why);
  SPEECHFACE_REQUIRE(probe, "no Vulkan device: " << why);
  probe.reset();
  testing::TempDir dir;
  scene::Scene scene = demo_still(dir.path(), 640, 360, {"id", "albedo"});
  const head::HeadGeometry head = head::load_head(scene.head.rig, 0);
  for (const char* lid : {"blink_left", "blink_right"})
    ASSERT_NE(std::find(head.shape_names.begin(), head.shape_names.end(), lid), head.shape_names.end())
        << "the shipped rig has no lid shape " << lid;
  std::set<float> eye_ids;
  for (size_t o = 0; o < head.objects.size(); ++o)
    if (scene::material_key(head.objects[o]) == "eyes") eye_ids.insert(static_cast<float>(o + 1));  // not brows, lashes
  ASSERT_EQ(eye_ids.size(), 2u);
  struct Look {
    int eye_pixels = 0;
    double albedo_sum = 0;
  };
  auto render = [&](float lids, float yaw) {
    scene.animation.constant.weights.assign(static_cast<size_t>(head.components), 0.0f);
    scene.animation.constant.eyes.blink_left = scene.animation.constant.eyes.blink_right = lids;
    scene.animation.constant.eyes.gaze_yaw_radians = yaw;
    render::RenderJobOptions job;
    job.quiet = true;
    scene.output.folder = dir.path() / ("lids" + std::to_string(lids) + "_yaw" + std::to_string(yaw));  // see above: the cache
    render::run_render_job(scene, job);
    OIIO::ImageBuf image((scene.output.folder / scene::frame_file_name(scene.output.pattern, 0)).string());
    EXPECT_TRUE(image.read());
    const int id = image.spec().channelindex("id");
    // The albedo's three channels: a brown iris differs from the sclera less in red than in green.
    const std::array<int, 3> albedo = {image.spec().channelindex("albedo.R"), image.spec().channelindex("albedo.G"),
                                       image.spec().channelindex("albedo.B")};
    Look look;
    for (int y = 0; y < 360; ++y)
      for (int x = 0; x < 640; ++x)
        if (eye_ids.count(image.getchannel(x, y, 0, id))) {
          ++look.eye_pixels;
          for (const int c : albedo) look.albedo_sum += image.getchannel(x, y, 0, c);
        }
    return look;
  };
  const Look open = render(0.0f, 0.0f), shut = render(1.0f, 0.0f), aside = render(0.0f, 0.087f);
  EXPECT_GT(open.eye_pixels, 100) << "the eyes should show at rest";
  EXPECT_LT(shut.eye_pixels, open.eye_pixels / 20) << "open " << open.eye_pixels << ", shut " << shut.eye_pixels;
  EXPECT_EQ(aside.eye_pixels, open.eye_pixels);
  EXPECT_GT(std::abs(aside.albedo_sum - open.albedo_sum), 0.5) << "the iris should move with the gaze";
}

}  // namespace
}  // namespace speechface
