// BVH (Biovision Hierarchy) motion files for bodies: the skeleton with H-Anim
// joint names and the body's offsets, one frame per output frame.
//
// Written: HIERARCHY with ROOT = the body's root joint (OFFSET = its neutral
// centre; CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation
// Yrotation), every other joint a JOINT (OFFSET = centre - parent centre;
// CHANNELS 3 Zrotation Xrotation Yrotation), leaf joints with an "End Site" of
// offset 0; MOTION with "Frames:" and "Frame Time:" (seconds) and one line per
// frame. Units: centimetres (what Blender's and MotionBuilder's importers
// expect by default) and degrees; the body frame (+Y up, +Z front) is BVH's
// usual one. A joint's channels are its local rotation R = Rz * Rx * Ry
// (intrinsic Z, then X, then Y: the order the channel list names), about its
// neutral frame (the bind pose has no rotation).
//
// Based on: the BVH format as documented by M. Meredith and S. Maddock,
// "Motion capture file formats explained" (Sheffield, 2001); Euler angle
// extraction for the ZXY order from the rotation matrix.
#pragma once

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "fba/body/body.h"
#include "fba/standard/status.h"

namespace fba::player {

struct BvhJoint {
  std::string name;
  int parent = -1;
  glm::dvec3 offset{0.0};          // centimetres
  std::vector<std::string> channels;  // e.g. "Zrotation"
};

struct BvhMotion {
  std::vector<BvhJoint> joints;     // file order (parents first)
  double frame_time = 0.0;          // seconds
  std::vector<std::vector<double>> frames;  // channel values per frame, file order
};

// One body pose as BVH channel values (local quaternions per body joint, the
// root's position in metres).
void bvh_frame(const std::vector<glm::quat>& local, const glm::vec3& root_position, std::vector<double>* out);

// The hierarchy of a body (joints in Body::joints order).
BvhMotion bvh_skeleton(const Body& body, double frame_rate);

// Writes atomically. Errors: kInvalidArgument (inconsistent sizes), kIoError.
Status write_bvh(const BvhMotion& motion, const std::string& path);
// Errors: kIoError, kSyntax ("file:line: what").
Status read_bvh(const std::string& path, BvhMotion* motion);

// Joint j's local rotation in frame f of a motion read back (from its rotation channels).
glm::dquat bvh_rotation(const BvhMotion& motion, std::size_t frame, std::size_t joint);

}  // namespace fba::player
