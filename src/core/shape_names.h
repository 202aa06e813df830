// The named shape sets character rigs carry for faces, one definition for the product:
// Apple ARKit's 52 blendshapes (ARFaceAnchor.BlendShapeLocation, in the order Live Link Face
// writes them) and Oculus' 15 visemes; and how a rig's own spelling of a name maps to them.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace speechface {

// "eyeBlinkLeft" ... "tongueOut": ARKit's own spelling, Live Link Face's column order.
const std::vector<std::string>& arkit_shape_names();
// "viseme_sil", "viseme_PP", ... "viseme_U": the Oculus Lipsync set.
const std::vector<std::string>& oculus_viseme_names();

// Both sets, ARKit's then Oculus': the order of an animation's named shapes
// (scene::FaceState::shapes).
const std::vector<std::string>& named_shape_names();
// The index of `canonical` (an ARKit or Oculus name as spelled above) in
// named_shape_names(), or -1.
int named_shape_index(std::string_view canonical);

// A rig's morph-target name as an ARKit or Oculus name, or nothing. Accepted spellings:
// the name itself, any letter case ("EyeBlinkLeft", Live Link's), Face Cap's and Reallusion's
// "_L" / "_R" for "Left" / "Right" ("eyeBlink_L"), and a prefix before the last '.' or '|'
// that exporters add ("shapes.eyeBlink_L", "Face|jawOpen").
std::optional<std::string> canonical_shape_name(std::string_view rig_name);

// The other side's name ("mouthSmileLeft" <-> "mouthSmileRight"), or nothing for a shape
// of the midline ("jawOpen").
std::optional<std::string> mirrored_shape_name(const std::string& arkit_name);

}  // namespace speechface
