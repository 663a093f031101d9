// Imports the MakeHuman base body (shared/data/bodies/makehuman: base.obj,
// default.mhskel, default_weights.mhw) as an fba::Body in the H-Anim neutral
// posture.
//
// Meshes: the `body` group as the skin, `helper-l-eye` / `helper-r-eye` as the
// eyeballs, `helper-upper-teeth`, `helper-lower-teeth`, `helper-tongue`
// (quads fanned into triangles, unused vertices dropped). Units: decimetres ->
// metres, moved so that the soles are on y = 0; MakeHuman's axes are already
// the body frame (+Y up, +Z front, its left on +X).
//
// Skeleton: the bones of kMakeHumanBoneMap define H-Anim joints (centre = the
// bone's head joint); every other bone belongs to the joint of its nearest
// mapped ancestor (twist bones, face bones, toes, breasts). A joint's skin
// weight is the sum of its bones' weights, kept to the 4 largest per vertex
// and renormalised (vertices without any weight copy the nearest weighted skin
// vertex).
//
// Bind pose: MakeHuman's rest pose is an A-pose (arms about 40 degrees out,
// elbows bent forward, legs slightly apart). It is re-posed by linear blend
// skinning with MakeHuman's own weights: each upper arm so that the arm hangs
// along H-Anim's shoulder->elbow direction with the elbow hinge on the body's
// X axis, the forearm straightened onto H-Anim's elbow->wrist direction, the
// hand turned so that its knuckle row runs front-to-back (palm facing the
// thigh, thumb forward; the turn about the forearm axis spread half on each
// forearm bone, the rest at the wrist); the legs brought parallel (only their
// sideways spread removed, feet kept flat). If a hanging hand would touch
// the thigh, the whole arm is abducted by the smallest whole degree that
// leaves 1 cm (reported in the notes).
//
// Based on: shared/data/bodies/makehuman/README.md (file contents);
// shared/spec/mpeg4-bap.md §0 (neutral posture) and §2 Table 2 (directions);
// twist-swing quaternion decomposition (e.g. Dobrowolski, "Swing-twist
// decomposition in Clifford algebra", 2015).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fba/body/body.h"
#include "fba/standard/status.h"

namespace fba::player {

// MakeHuman bone -> H-Anim joint, for the bones that define a joint.
const std::vector<std::pair<const char*, const char*>>& makehuman_bone_map();

// Reads the three files from `dir`. notes gets what was done (re-pose angles).
// Errors: kIoError (missing file), kSyntax (bad OBJ/JSON: "file: what"),
// kInvalidMesh (a mapped bone or group is missing).
Status import_makehuman(const std::string& dir, Body* body, std::vector<std::string>* notes);

}  // namespace fba::player
