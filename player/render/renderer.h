// Renderer: draws a (deformed) face into an RGBA image.
//
// Per frame: smooth vertex normals of the deformed meshes (area-weighted,
// welded across vertices that share a neutral position so UV seams do not
// show), projection through a camera framed on the neutral face
// (player/render/camera.h), rasterization of every triangle of every mesh into a
// visibility buffer with `supersample`² samples per pixel
// (player/render/rasterizer.h), then shading: for each pixel, every distinct triangle
// among its samples is shaded once at the centroid of its samples
// (perspective-correct attributes) and the results are averaged with the
// background by sample count (anti-aliased edges; the same as 4× supersampling
// wherever a pixel holds one surface, at a quarter of the shading cost).
//
// Shading (linear RGB, output sRGB): ambient + a key light (upper left of the
// camera) + a fill light (right), both fixed to the camera, Lambert diffuse and
// a Blinn highlight per material, evaluated at the vertices and interpolated
// (Gouraud; per pixel for painted eyes), times the per-pixel base colour. Materials by mesh role:
//   - a mesh with a base-colour texture: texture (sRGB, bilinear, v = 0 at the
//     top, wrapping) × base_color;
//   - untextured skin, teeth, tongue: a built-in colour for the role;
//   - untextured eyes: sclera, iris and pupil painted around the gaze axis
//     (eyeball centre -> FP 3.5 / 3.6, or +Z), attached to the neutral mesh so
//     they turn with the eyeball (FAPs 23-26);
//   - kOther meshes: their base_color (× texture).
// Back faces of the skin (the inside of the head, seen through the mouth, eye
// or neck openings) are shaded as a dark inner-mouth colour, so the background
// never shows through a head; back faces of other open meshes (hair, brows,
// throat, teeth) are lit like front faces with the normal flipped. When the skin has a mouth opening (a boundary loop of the skin mesh
// around the lips' FPs 2.2/2.3, or 8.1/8.2), the renderer also closes it every
// frame with a mouth cavity: a cone from the (deformed) inner-lip loop to a
// point 0.6 MW0 behind it along the loop's normal, shaded dark red and darker
// towards the back, drawn as a backdrop (at the far end of the depth range) so
// that it shows only where the face's own mouth geometry leaves a gap. So an open mouth shows dark even on a face mask (no back of
// the head), with teeth and tongue in front. A face without eyeball meshes
// gets its eye openings (skin loops around FP 3.5 / 3.6) closed the same way
// by a shallow cap painted as an eye (sclera, iris, pupil centred in the
// opening, looking straight ahead: such a face cannot turn its eyes).
// Teeth and tongue are darkened as they lie deeper behind the lips (a cheap
// stand-in for the mouth's occlusion).
//
// Deterministic: the same face, positions and options give the same bytes
// (one thread per frame; no dependence on other frames or threads).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "fba/face/face.h"
#include "fba/standard/status.h"
#include "player/render/camera.h"
#include "player/render/rasterizer.h"

namespace fba::player {

struct RenderOptions {
  int width = 512;   // pixels, 1..16384
  int height = 512;
  int supersample = 2;  // samples per pixel side (1..4): 2 = 4 samples per pixel
  CameraOptions camera;
  std::uint8_t background[3] = {40, 44, 52};  // sRGB
};

// Per-mesh positions (fba::MeshPositions, fba/face/face.h): positions[m] has
// face.meshes[m].positions.size() entries (model units), or is empty to draw
// mesh m neutral.

// Holds what is computed once per face (materials, camera, welding) and the
// per-frame buffers, so render() does not allocate after the first frame. One
// Renderer per thread; the face must outlive it and not change.
class Renderer {
 public:
  // Errors: kInvalidArgument (sizes, supersample), kInvalidMesh (a triangle
  // indexes past its mesh's vertices, too many triangles), those of frame_face.
  Status init(const fba::Face& face, const RenderOptions& options);

  // Renders one frame into *out (resized to width x height). Errors:
  // kInvalidArgument when positions has the wrong number of meshes or vertices,
  // or init() did not succeed.
  Status render(const fba::MeshPositions& positions, fba::Image* out);

  const Camera& camera() const { return camera_; }
  const RenderOptions& options() const { return options_; }

 private:
  struct MeshData {
    std::vector<std::uint32_t> weld;      // vertex -> first vertex with the same neutral position
    std::vector<glm::vec3> normals;       // per vertex, this frame
    std::vector<glm::vec4> light;         // per vertex, this frame: (diffuse, specular) front, back
    std::vector<ScreenVertex> screen;     // per vertex, this frame
    std::uint32_t first_triangle = 0;     // global triangle index of triangles[0]
    bool closed = false;                  // no boundary edge: back faces never show, not drawn
    // Boundary loops (openings) of an open mesh, and their screen bounding
    // boxes this frame (min x, min y, max x, max y in samples): a back face of
    // the skin can only be seen through an opening, so only back faces whose
    // box meets an opening's box are drawn.
    std::vector<std::vector<std::uint32_t>> loops;
    std::vector<glm::vec4> loop_boxes;
  };
  struct MaterialData {
    int kind = 0;           // see renderer.cpp
    glm::vec3 color{0.8f};  // linear RGB
    const fba::Image* texture = nullptr;
    float specular = 0.0f, shininess = 16.0f;
    glm::vec3 eye_centre{0.0f}, eye_axis{0.0f, 0.0f, 1.0f};  // neutral, for painted eyes
    float lip_z = 0.0f, depth_scale = 1.0f;  // teeth/tongue darkening
    bool back_is_inside = false;  // back faces show the inner-mouth colour (skin), else lit two-sided
  };

  struct Palette;  // built-in material colours (renderer.cpp)
  std::shared_ptr<const Palette> palette_;
  const float* to_linear_ = nullptr;  // sRGB byte -> linear table (renderer.cpp)

  // An opening of the skin closed by the renderer (see above): a fan from a
  // boundary loop to a back point. The mouth shows a dark cavity; an eye
  // opening of a face without eyeball meshes shows a painted eye.
  struct Cavity {
    bool eye = false;                  // false: mouth
    int mesh = -1;                     // skin mesh holding the loop
    std::vector<std::uint32_t> loop;   // vertex ids, in loop order
    float depth = 0.0f;                // model units behind the loop
    float sign = 1.0f;                 // orients the loop normal to the front
    std::vector<ScreenVertex> screen;  // loop vertices, then the back point (this frame)
    std::uint32_t first_triangle = 0;  // global index of the first fan triangle
    // This frame, model units: loop centroid, unit normal (to the front), loop radius.
    glm::vec3 centre{0.0f}, normal{0.0f, 0.0f, 1.0f};
    float radius = 0.0f;
    std::vector<glm::vec3> points;     // loop vertices, then the back point (this frame)
  };

  // The steps of render(), in order.
  Status check_positions(const fba::MeshPositions& positions) const;
  void shade_vertices(std::size_t m, const std::vector<glm::vec3>& pos);
  void draw_mesh(std::size_t m);
  void draw_cavities(const fba::MeshPositions& positions);
  void resolve(const fba::MeshPositions& positions, fba::Image* out) const;
  glm::vec3 shade(std::uint32_t id, glm::vec2 sample_point, const fba::MeshPositions& positions) const;
  // (diffuse factor, specular) of a unit normal seen along `view` (unit, towards the eye).
  glm::vec2 light(glm::vec3 n, glm::vec3 view, float specular, float shininess) const;
  void find_cavities(const fba::Face& face);

  const fba::Face* face_ = nullptr;
  RenderOptions options_;
  Camera camera_;
  std::vector<MeshData> meshes_;
  std::vector<MaterialData> materials_;
  std::vector<std::uint32_t> triangle_mesh_;  // global triangle -> mesh (meshes_.size() + k: cavity k)
  std::vector<Cavity> cavities_;
  std::vector<glm::vec3> accum_;             // normal accumulation scratch
  glm::vec3 background_linear_{0.0f};
  glm::vec3 key_dir_{0.0f}, fill_dir_{0.0f};  // unit, towards the lights, model space
  Rasterizer raster_;
  bool ready_ = false;
};

// One-shot convenience: init + render (allocates; use a Renderer for sequences).
Status render_face(const fba::Face& face, const fba::MeshPositions& positions,
                   const RenderOptions& options, fba::Image* out);

}  // namespace fba::player
