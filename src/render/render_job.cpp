#include "render/render_job.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/progress.h"
#include "render/camera_metadata.h"
#include "render/cryptomatte.h"
#include "render/framing.h"
#include "render/frame_writer.h"
#include "render/contact_sheet.h"
#include "render/preview_writer.h"
#include "character/character.h"
#include "core/shape_names.h"
#include "head/head_loader.h"
#include "scene/animation.h"
#include "scene/materials.h"
#include "scene/scene_file.h"

namespace speechface::render {

namespace fs = std::filesystem;

RenderJobOptions render_job_options(const std::string& frames, const fs::path& out, bool resume) {
  RenderJobOptions job;
  if (!frames.empty()) {
    const scene::FrameRange range = scene::parse_frame_range(frames);
    job.first_frame = range.first;
    job.last_frame = range.last;
  }
  if (!out.empty()) job.out = out;
  job.resume = resume;
  return job;
}

void prepare_output_folder(const fs::path& folder, bool resume, bool quiet) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) fail_in_file(folder, "cannot create the output folder: " + ec.message());
  if (::access(folder.c_str(), W_OK) != 0)
    fail_in_file(folder, std::string("the output folder is not writable: ") + std::strerror(errno) + "; nothing rendered");
  if (resume) {
    const int stale = remove_stale_partials(folder);
    if (stale > 0 && !quiet)
      std::fprintf(stderr, "render: removed %d partial file(s) a killed render left in %s\n", stale, folder.c_str());
  }
}

namespace {
// Textures by object name onto the geometry's objects (an object without one: untextured).
void attach_textures(head::HeadGeometry& geometry, std::map<std::string, head::ObjectTexture> textures) {
  if (textures.empty()) return;
  geometry.object_textures.resize(geometry.objects.size());
  for (size_t o = 0; o < geometry.objects.size(); ++o)
    if (auto t = textures.find(geometry.objects[o]); t != textures.end()) geometry.object_textures[o] = std::move(t->second);
  geometry.validate();
}

// The jaw angle of a frame whose animation gives none: the default head's follows its PCA
// weights (the rig's degrees per weight); a character's jaw bone (character::Character::
// jaw_bone) turns as its jawOpen says (a Live Link track gives shapes alone).
float implied_jaw_radians(const SceneHead& h, const scene::FaceState& face) {
  if (!h.character) return head::jaw_radians_from_weights(h.geometry, face.weights);
  const size_t jaw_open = static_cast<size_t>(named_shape_index("jawOpen"));
  return face.shapes.size() > jaw_open ? face.shapes[jaw_open] * character::kJawOpenRadians : 0.0f;
}
}  // namespace

SceneHead load_scene_head(const fs::path& rig, int subdivision_level) {
  SceneHead out;
  if (!character::is_character_file(rig)) {
    if (rig.extension() != ".json") {
      out.geometry = head::load_head(rig, subdivision_level);
      return out;
    }
    // A rig's textures carry the colour of their objects (scene::textured_object_colours).
    const head::Rig r = head::read_rig(rig);
    out.geometry = head::load_head(r, rig, subdivision_level);
    std::map<std::string, head::ObjectTexture> textures;
    std::vector<std::string> textured;
    for (const auto& [group, file] : r.textures) {
      textures[group] = character::read_texture(rig.parent_path() / file);
      textured.push_back(group);
    }
    out.file_colours = scene::textured_object_colours(textured);
    attach_textures(out.geometry, std::move(textures));
    return out;
  }
  character::Character c = character::read_character(rig);
  try {
    out.geometry = head::head_from_rig(c.rig, subdivision_level);
  } catch (const Error& e) {
    fail_in_file(rig, e.what());
  }
  out.file_colours = std::move(c.base_colours);
  attach_textures(out.geometry, std::move(c.textures));
  out.character = true;
  return out;
}

RenderJobResult run_render_job(const scene::Scene& scene, const RenderJobOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<scene::Animation> animation;
  if (!scene.animation.file.empty()) animation = scene::read_animation(scene.animation.file);

  // Without a last frame, an animated scene runs for the animation's length at the
  // scene's fps (frame n shows time n / fps), a still for one frame.
  const int scene_last = scene::last_frame(scene.output, animation ? animation->duration() : 0.0);
  const int first = options.first_frame.value_or(scene.output.first_frame);
  const int last = options.last_frame.value_or(scene_last);
  if (last < first) throw Error("render: frame range " + std::to_string(first) + "-" + std::to_string(last) + " is empty");
  // A range is a part of the scene's (a farm chunk, an excerpt): frames past its end would
  // all repeat the last pose, up to ten million of them.
  if (first < scene.output.first_frame || last > scene_last)
    throw Error(scene.file.string() + ": --frames " + std::to_string(first) + "-" + std::to_string(last) +
                " lies outside the scene's frames " + std::to_string(scene.output.first_frame) + "-" +
                std::to_string(scene_last) +
                (animation ? std::string(" (its animation's length at its fps)")
                           : std::string(" (a still renders first_frame only; [output] last_frame renders more)")));
  if (!scene.output.contact_sheet.empty()) {
    // Each kept frame is held whole until the sheet is laid out: bound what that holds.
    const double tiles = std::floor((scene_last - scene.output.first_frame) / double(scene.output.contact_sheet_every)) + 1;
    if (tiles > scene::kMaxSheetTiles)
      throw Error(scene.file.string() + ": [output] contact_sheet_every = " + std::to_string(scene.output.contact_sheet_every) +
                  " puts " + std::to_string(static_cast<long>(tiles)) + " frames on the contact sheet; at most " +
                  std::to_string(scene::kMaxSheetTiles) + " (raise contact_sheet_every)");
  }
  const fs::path folder = options.out.value_or(scene.output.folder);
  prepare_output_folder(folder, options.resume, options.quiet);

  vk::Context ctx;
  const SceneHead scene_head = load_scene_head(scene.head.rig, scene.render.subdivision_level);
  const head::HeadGeometry& head = scene_head.geometry;
  // A character moves by its named shapes alone: an animation without them would render a
  // still at rest, which is never what was asked.
  if (scene_head.character && (animation ? !animation->has_shapes : scene.animation.constant.shapes.empty()))
    throw Error(scene.file.string() + ": [head] rig " + scene.head.rig.filename().string() +
                " is a character driven by ARKit / Oculus shape weights, and " +
                (animation ? scene.animation.file.string() + " has none (`speechface arkit` solves them)"
                           : std::string("[animation] gives none (shapes = { jawOpen = 0.5 })")));
  if (animation && animation->components > head.components && head.components > 0)
    throw Error(scene.animation.file.string() + ": " + std::to_string(animation->components) +
                " components, but the rig has " + std::to_string(head.components));
  HeadRenderer renderer(ctx, head, scene.render, scene.output.aovs);
  const bool motion = renderer.layout().has(Aov::motion);
  // Motion blur renders the beauty alone at each sub-frame time (a still has nothing to blur).
  std::unique_ptr<HeadRenderer> blur_renderer;
  if (scene.render.motion_blur > 0.0f && animation && renderer.layout().has(Aov::beauty))
    blur_renderer = std::make_unique<HeadRenderer>(ctx, head, scene.render, std::vector<std::string>{"beauty"});
  std::vector<float> blur_storage;
  const scene::Camera camera =
      scene.camera_given ? scene.camera : portrait_camera(head, scene.render.width, scene.render.height);
  Lighting lighting{scene.lights, scene::materials_for(head.objects, scene.head, scene_head.file_colours), std::nullopt};
  if (!scene.environment.empty()) lighting.environment = load_environment(scene.environment, scene.environment_intensity);
  // The id AOV's legend: id k (1-based) is the k-th name, comma-separated.
  std::string object_names;
  for (const std::string& o : head.objects) object_names += (object_names.empty() ? "" : ",") + o;
  FrameWriter writer(options.writer_threads, 2);
  ExrOptions exr;
  exr.compression = scene.output.compression;
  exr.float_channels = {"Z", "id"};
  std::vector<std::pair<std::string, std::string>> crypto_metadata;
  if (renderer.layout().has(Aov::cryptomatte)) {
    // Ids are hash bits and must stay 32-bit; coverage beside them too (the specification).
    for (const std::string& c : renderer.layout().channels)
      if (c.rfind(kCryptoObject, 0) == 0 || c.rfind(kCryptoMaterial, 0) == 0) exr.float_channels.push_back(c);
    std::vector<std::string> material_names;
    for (const std::string& o : head.objects) {
      const std::string m = scene::material_key(o);
      if (std::find(material_names.begin(), material_names.end(), m) == material_names.end()) material_names.push_back(m);
    }
    // A layer's name is its channels' prefix: Blender's are within the view layer.
    const std::string object_layer = channel_name(kCryptoObject, scene.output.channel_names);
    const std::string material_layer = channel_name(kCryptoMaterial, scene.output.channel_names);
    crypto_metadata = cryptomatte_metadata(object_layer, head.objects);
    for (auto& kv : cryptomatte_metadata(material_layer, material_names)) crypto_metadata.push_back(std::move(kv));
  }
  // The channels as the scene names them (the renderer's names are speechface's).
  std::vector<std::string> channel_names;
  for (const std::string& c : renderer.layout().channels)
    channel_names.push_back(channel_name(c, scene.output.channel_names));
  for (std::string& c : exr.float_channels) c = channel_name(c, scene.output.channel_names);
  if (scene.output.multipart) {
    // One part per group, named as the scene names the group, in the scene's order.
    const AovLayout& layout = renderer.layout();
    const std::vector<std::string>& names = aov_names();
    for (const std::string& aov : scene.output.aovs) {
      const size_t g = static_cast<size_t>(std::find(names.begin(), names.end(), aov) - names.begin());
      const auto group = channel_names.begin() + layout.offset[g];
      exr.parts.push_back({aov, std::vector<std::string>(group, group + layout.count[g])});
    }
  }
  exr.alpha_channel = channel_name("A", scene.output.channel_names);
  exr.depth_channel = channel_name("Z", scene.output.channel_names);

  // The movie of exactly the frames this job covers (rendered, or read back when resumed).
  // Only for the scene's whole range: a farm chunk or a --frames excerpt would otherwise
  // overwrite the movie with a piece of it (the farm makes its preview once, after the chunks).
  // The contact sheet likewise.
  std::unique_ptr<PreviewWriter> preview;
  std::unique_ptr<ContactSheet> sheet;
  const bool whole_range = first == scene.output.first_frame && last == scene_last;
  const bool wants_previews = !scene.output.preview.empty() || !scene.output.contact_sheet.empty();
  if (wants_previews && !whole_range && !options.quiet)
    std::fprintf(stderr, "render: no preview or contact sheet for frames %d-%d, a part of the scene's %d-%d\n", first,
                 last, scene.output.first_frame, scene_last);
  if (wants_previews && whole_range && !renderer.layout().has(Aov::beauty))
    throw Error(scene.file.string() + ": [output] preview and contact_sheet need the beauty among the aovs");
  if (!scene.output.contact_sheet.empty() && whole_range) {
    ContactSheetOptions o;
    o.every = scene.output.contact_sheet_every;
    o.columns = scene.output.contact_sheet_columns;
    o.tile_width = scene.output.contact_sheet_tile_width;
    const std::string coverage = renderer.layout().has(Aov::id) ? channel_name("id", scene.output.channel_names) : "";
    sheet = std::make_unique<ContactSheet>(scene.output.contact_sheet, scene.render.width, scene.render.height, o,
                                           channel_name("R", scene.output.channel_names), coverage);
  }
  if (!scene.output.preview.empty() && whole_range) {
    preview = std::make_unique<PreviewWriter>(scene.output.preview, scene.render.width, scene.render.height,
                                              scene.output.fps, scene.animation.audio,
                                              channel_name("R", scene.output.channel_names));
  }
  RenderJobResult result;
  // What every farm chunk pays before its first frame (docs/benchmarks.md sizes chunks by it).
  result.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Progress progress("render", static_cast<size_t>(last - first + 1));
  for (int frame = first; frame <= last; ++frame) {
    if (interrupt_requested()) {
      writer.finish();  // frames already rendered are written whole
      throw Error("interrupted after " + std::to_string(result.rendered) +
                  " frames; they are complete, and `--resume` continues from there");
    }
    const fs::path path = folder / scene::frame_file_name(scene.output.pattern, frame);
    // Resume keeps a frame only if it reads back whole; a damaged one is rendered again
    // (the atomic write replaces it), and a folder in its place is an error there.
    std::optional<Image> resumed;
    if (options.resume && fs::exists(path)) {
      resumed = read_complete_frame(path);  // read once: the check and the preview's pixels
      if (!resumed && !options.quiet)
        std::fprintf(stderr, "render: %s does not read back whole; rendering it again\n", path.c_str());
    }
    if (resumed) {
      if (preview) preview->add(*resumed);
      if (sheet) sheet->add(*resumed);
      ++result.skipped;
      progress.advance(1, "skipped " + path.filename().string());
      continue;
    }
    auto face_at_time = [&](double t) {
      scene::FaceState face = animation ? animation->at_time(t) : scene.animation.constant;
      // A still's jaw is its jaw_degrees; a character's still without one takes its jawOpen's.
      const bool jaw_given = animation ? animation->has_jaw : (!scene_head.character || face.jaw_radians != 0.0f);
      if (!jaw_given) face.jaw_radians = implied_jaw_radians(scene_head, face);
      return face;
    };
    auto face_at = [&](int f) { return face_at_time(static_cast<double>(f) / scene.output.fps); };
    const scene::FaceState face = face_at(frame);
    // Motion is measured from the animation one frame earlier (not the frame rendered
    // before), so chunks, resumes and single frames get the same vectors.
    const scene::FaceState previous = motion ? face_at(frame - 1) : face;
    Image image = renderer.render(camera, lighting, face, motion ? &previous : nullptr, writer.recycled_pixels());
    if (blur_renderer) {
      // A box filter over the shutter, centred on the frame's time: the mean of renders at
      // evenly spaced sub-frame times replaces the beauty; the other AOVs stay the frame's.
      const int samples = scene.render.motion_blur_samples;
      const double shutter = scene.render.motion_blur / scene.output.fps;
      std::vector<double> sum(static_cast<size_t>(image.width) * image.height * 4, 0.0);
      for (int k = 0; k < samples; ++k) {
        const double t = frame / scene.output.fps + shutter * ((k + 0.5) / samples - 0.5);
        Image sub = blur_renderer->render(camera, lighting, face_at_time(t), nullptr, std::move(blur_storage));
        for (size_t i = 0; i < sum.size(); ++i) sum[i] += sub.pixels[i];
        blur_storage = std::move(sub.pixels);
      }
      const size_t nc = image.channels.size(), r = static_cast<size_t>(image.channel_index("R"));
      for (size_t p = 0; p < sum.size() / 4; ++p)
        for (size_t c = 0; c < 4; ++c) image.pixels[p * nc + r + c] = static_cast<float>(sum[p * 4 + c] / samples);
    }
    const StageTimings& t = renderer.timings();
    StageTimings& m = result.mean_timings;
    m.morph += t.morph, m.jaw += t.jaw, m.stencils += t.stencils, m.normals += t.normals;
    m.shadow += t.shadow, m.raster += t.raster, m.shade += t.shade, m.readback += t.readback;
    exr.metadata = frame_provenance(frame, scene.file.filename().string(), ctx.info().name,
                                    ctx.info().driver_name + " " + ctx.info().driver_info);
    exr.metadata.insert(exr.metadata.end(), {{"speechface:scene_hash", scene.hash}, {"speechface:objects", object_names}});
    exr.metadata.insert(exr.metadata.end(), crypto_metadata.begin(), crypto_metadata.end());
    const CameraMetadata cam = camera_metadata(camera, scene.render.width, scene.render.height);
    exr.matrices = {{"worldToCamera", exr_matrix(cam.world_to_camera)}, {"worldToNDC", exr_matrix(cam.world_to_ndc)}};
    exr.floats = {{"camera:focal_length_mm", cam.focal_length_mm},
                  {"camera:aperture_horizontal_mm", cam.aperture_mm[0]},
                  {"camera:aperture_vertical_mm", cam.aperture_mm[1]},
                  {"camera:fov_vertical_degrees", camera.fov_y_degrees}};
    image.channels = channel_names;
    if (preview) preview->add(image);
    if (sheet) sheet->add(image);
    writer.submit(path, std::move(image), exr);
    ++result.rendered;
    if (!options.quiet) progress.advance(1);
  }
  writer.finish();
  if (preview) preview->finish();
  if (sheet) sheet->finish();
  progress.finish();
  if (result.rendered > 0) {
    const double n = result.rendered;
    StageTimings& m = result.mean_timings;
    m.morph /= n, m.jaw /= n, m.stencils /= n, m.normals /= n, m.shadow /= n, m.raster /= n, m.shade /= n;
    m.readback /= n;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace speechface::render
