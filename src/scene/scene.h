// A scene: what to render (head rig, animation), how (camera, lights, materials,
// render settings) and where to (output). Read from TOML by scene/scene_file.h.
#pragma once
#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace speechface::scene {

struct Camera {
  glm::vec3 position{0.0f, 0.0f, 600.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 30.0f;
  float near_clip = 10.0f;
  float far_clip = 5000.0f;
};

// The key and one more (a rim or a second key): each casting light costs a shadow pass and
// its lookups in every shaded pixel.
inline constexpr int kMaxShadowingLights = 2;

struct Light {
  enum class Type { directional, point };
  Type type = Type::directional;
  glm::vec3 direction{0.0f, 0.0f, 1.0f};  // directional: towards the light
  glm::vec3 position{0.0f};               // point
  glm::vec3 colour{1.0f};
  float intensity = 1.0f;  // directional: 1 lights a white diffuser facing it to 1; point: same at 1 unit
  bool shadow = false;     // casts a shadow (a map of its own; at most kMaxShadowingLights do)
};

struct Material {
  glm::vec3 base_colour{0.8f};  // linear
  float roughness = 0.5f;
  float specular = 0.04f;        // F0 reflectance at normal incidence
  float subsurface = 0.0f;       // 0..1 share of the wrapped, tinted diffuse
  float wrap = 0.0f;             // 0..1 how far light wraps past the terminator
  glm::vec3 subsurface_tint{1.0f, 0.35f, 0.25f};
  bool eye = false;              // procedural sclera / iris / pupil
  glm::vec3 iris_colour{0.25f, 0.35f, 0.45f};
  float iris_degrees = 32.0f;    // angular radius of the iris seen from the eye centre
  // Inside the mouth: light falls off as exp(-d / cavity_depth), d the depth behind the
  // mouth's front (-z in the rig's frame, whose origin is the mouth, facing +z), in the
  // rig's units; 0: none. Stands in for the occlusion of the lips, cheeks and palate.
  float cavity_depth = 0.0f;
  // The lips' albedo (linear) where the rig's lip region covers the surface; negative: no tint.
  glm::vec3 lip_colour{-1.0f};
  bool hidden = false;  // not drawn at all (the hair, unless [head] hair = true)
};

struct RenderSettings {
  int width = 640;
  int height = 360;
  int subdivision_level = 2;  // 0..4
  int samples = 4;            // MSAA: 1, 4 or 8 (8 only where the device offers it)
  glm::vec3 background{0.05f, 0.05f, 0.06f};
  bool transparent = false;   // alpha 0 outside the head instead of the background colour
  int shadow_map_size = 2048;
  // How wide the key light's shadow edges are, in the head's units (mm): a light of some
  // size (a softbox) gives a penumbra, a point gives none (0: hard edges). 2 mm: the soft
  // edge a studio key gives a nose's shadow a few cm away, and wider than a 720p portrait's
  // pixel (0.35 mm) three times over.
  float shadow_penumbra = 2.0f;
  glm::vec3 ambient{0.03f, 0.035f, 0.04f};
  // Motion blur baked into the beauty: the shutter's share of a frame (0 off .. 1), centred
  // on the frame's time, evaluated at `motion_blur_samples` evenly spaced sub-frame times.
  float motion_blur = 0.0f;
  int motion_blur_samples = 8;
};

// The eyes of a frame: each upper lid's closure (0 open .. 1 shut: the rig's shapes
// "blink_left" / "blink_right") and the gaze, rotated from straight ahead (+z) by a yaw
// towards the subject's left (+x) and a pitch upwards (+y); and the brows above them, each
// raised 0 (rest) .. 1 (the rig's full "brow_raise_left" / "brow_raise_right" shape).
struct EyeState {
  float blink_left = 0.0f, blink_right = 0.0f;
  float gaze_yaw_radians = 0.0f, gaze_pitch_radians = 0.0f;
  float brow_raise_left = 0.0f, brow_raise_right = 0.0f;
};

// One frame's face state: PCA weights (in the model's units), the jaw angle and the eyes;
// for a user's character rig, the ARKit / Oculus shapes' weights 0..1 (empty, or one per
// core/shape_names.h's named_shape_names(), in that order).
struct FaceState {
  std::vector<float> weights;
  float jaw_radians = 0.0f;
  EyeState eyes;
  std::vector<float> shapes;
};

}  // namespace speechface::scene

namespace speechface::scene {

struct OutputSettings {
  std::filesystem::path folder = "out/render";  // relative paths: to the scene file's folder
  std::string pattern = "frame_{:04d}.exr";     // {} or {:0Nd} takes the frame number
  double fps = 25.0;
  int first_frame = 0;
  int last_frame = -1;  // inclusive; -1: the animation file's length at fps (else first_frame)
  std::vector<std::string> aovs = {"beauty", "Z", "N", "albedo", "id"};
  std::string compression = "zip";
  std::string channel_names = "speechface";  // or "blender" (render/aov_layout.h)
  bool multipart = false;                     // one EXR part per AOV group
  std::filesystem::path preview;              // an sRGB H.264 movie of the frames; empty: none
  // A PNG of every contact_sheet_every-th frame's beauty, cropped to the head, in rows of
  // contact_sheet_columns tiles contact_sheet_tile_width wide (render/contact_sheet.h).
  std::filesystem::path contact_sheet;
  int contact_sheet_every = 10;
  int contact_sheet_columns = 5;
  int contact_sheet_tile_width = 320;
};

struct HeadSettings {
  std::filesystem::path rig;                   // a rig (see docs/rig-format.md), an OBJ mesh or a character (glTF, FBX)
  // A character's ARKit / Oculus shapes are solved on this head (its rig/ and arkit.json) from
  // the face model's animation (docs/retarget.md).
  std::filesystem::path arkit_head;
  std::map<std::string, Material> materials;   // by object name: skin, teeth, tongue, palate, eyes ...
  // The head's hair (an object named "hair": the default head's MakeHuman short02) is drawn
  // only when asked: the default head is shown bald, as the paper's is.
  bool hair = false;
};

struct AnimationSettings {
  std::filesystem::path file;  // per-frame weights (ANIM JSON/CSV); empty: constant weights
  // Audio-driven: the render synthesizes the animation from this speech with this model
  // (`speechface animate`) and caches it as `file` in the output folder.
  std::filesystem::path audio, model;
  std::string method;          // a face::Method name; empty: the model's cross-validated choice
  FileLoc method_place;        // where the scene names it (production/ checks the name: scene/ has no face model)
  // The script, when known: the audio is force-aligned to its phones (pipeline/script.h).
  std::string text;
  std::filesystem::path text_file;
  std::string language = "en";
  std::string adapt;  // speaker adaptation (pipeline/speaker.h names); empty: the default
  std::string recognizer;  // without a script: "words" | "phones"; empty: the language's default
  bool eyes = true;        // audio-driven: blinks and gaze shifts (pipeline/eye_motion.h)
  bool brows = true;       // audio-driven: brow raises on pitch accents (pipeline/brow_motion.h)
  bool trust_script = false;  // with a script: align to it even where the mismatch check doubts it
  std::optional<double> posterior_scale;  // without a script (pipeline/uncertain_recognition.h); unset: the default
  std::uint64_t seed = 1;  // ... and their seed
  FaceState constant;          // used when `file` is empty
};

struct Scene {
  std::filesystem::path file;  // the scene file itself
  std::string hash;            // FNV-1a of its bytes, written into every frame's metadata
  OutputSettings output;
  Camera camera;
  bool camera_given = false;  // the file has [camera]; without it the renderer frames the head
  std::vector<Light> lights;
  std::filesystem::path environment;  // optional lat-long EXR: image-based ambient light
  float environment_intensity = 1.0f;
  HeadSettings head;
  AnimationSettings animation;
  RenderSettings render;
};

// Frame numbers run 0..kMaxFrame: 111 hours at 25 fps, and far from int's overflow.
inline constexpr int kMaxFrame = 10'000'000;
// The largest image a scene renders (8K UHD): beyond it the GPU's buffers run out long
// before a message could say why.
inline constexpr long kMaxFramePixels = 7680L * 4320L;

// A face weight (PCA weights are in the model's units, mm: real ones stay within +-50) may
// not exceed this in size: beyond it the morph overflows float and the head turns to NaN.
inline constexpr double kMaxFaceWeight = 1e4;
// A jaw angle beyond a quarter turn is no jaw.
inline constexpr double kMaxJawDegrees = 90.0;
// A contact sheet's width in pixels, and the most tiles it holds.
inline constexpr int kMaxSheetSide = 16384;
inline constexpr int kMaxSheetTiles = 500;

struct FrameRange {
  int first = 0, last = 0;  // inclusive
  bool operator==(const FrameRange&) const = default;
};
// The one --frames grammar (render, farm status): "A-B" or "N", whole decimal numbers in
// 0..kMaxFrame, A <= B. Throws Error naming `option`.
FrameRange parse_frame_range(std::string_view text, std::string_view option = "--frames");

// Formats `pattern` for a frame number; throws Error for a pattern without {} or {:0Nd}.
std::string frame_file_name(const std::string& pattern, int frame);
// Throws Error unless `pattern` is a frame file name: one {} or {:0Nd}, no folder part
// ('/' or '..'), ending in .exr. Frames stay inside the output folder (issue 35).
void check_frame_pattern(const std::string& pattern);

// The last frame a scene renders: [output] last_frame, or without one the length of its
// animation (`animation_seconds`, 0 for none) at the scene's fps, frame n showing n / fps;
// a still renders first_frame only. The one rule for render and the farm's chunking.
int last_frame(const OutputSettings& output, double animation_seconds);

}  // namespace speechface::scene
