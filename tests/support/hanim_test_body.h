// The tests' full H-Anim skeleton (all 89 joints at their Table 2 default
// centres, fba/body/hanim.h) with one tiny mesh: two marker vertices per
// joint, at fixed offsets from its centre, weighted 1 to it. Joint i of the
// body is H-Anim joint i.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "fba/body/body.h"
#include "fba/body/hanim.h"

namespace fba::test {

inline const glm::vec3 kMarkA(0.010f, 0.020f, 0.030f), kMarkB(-0.020f, 0.010f, 0.015f);

inline Body hanim_body() {
  Body b;
  b.name = "hanim";
  Mesh m;
  m.name = "markers";
  SkinWeights sw;
  for (int h = 0; h < kNumHanimJoints; ++h) {
    BodyJoint j;
    j.name = hanim_joint(h).name;
    j.parent = hanim_joint(h).parent;
    j.centre = hanim_joint(h).centre;
    b.joints.push_back(j);
    for (const glm::vec3& off : {kMarkA, kMarkB}) {
      m.positions.push_back(j.centre + off);
      sw.joints.push_back({static_cast<std::uint16_t>(h), 0, 0, 0});
      sw.weights.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
    }
  }
  m.triangles.emplace_back(0, 1, 2);
  b.meshes.meshes.push_back(m);
  b.skin.push_back(sw);
  return b;
}

}  // namespace fba::test
