// Camera math of docs/rendering.md ("Camera"); client/src/core/camera.js is the
// same computation in JS and must stay identical.
#pragma once
#include <glm/glm.hpp>

#include "merian/ground.h"

namespace merian::render {

// A view as the URL gives it (docs/server.md "Parameters").
struct Camera {
  double lon = 0, lat = 0, height = 0;  // degrees, metres (ellipsoidal)
  double heading = 0, pitch = -45;      // degrees; pitch < 0 looks down
  double fov = 45;                      // vertical, degrees
};

// Points at infinity project to depth 1 - ε (Everitt & Kilgard 2002, "tweaked"
// infinite projection): 2⁻²⁰ keeps them several 24-bit depth steps inside the
// clip volume after float32 rounding in any GL implementation.
inline constexpr double kInfiniteEpsilon = 1.0 / 1048576.0;

struct FrameCamera {
  glm::dmat4 view{1.0}, projection{1.0};
  glm::dvec3 eye{0.0}, forward{0.0, 1.0, 0.0};  // root frame
  // `far` is not a clip plane (the projection has none): it is the distance
  // the shading passes treat as "nothing here" (edge map, fog).
  double near = 1, far = 1e5, fov = 45;          // fov vertical, degrees
  int width = 1, height = 1;
  // half-diagonal of the tileset's root box (m; 0: none): style distances
  // scale with it (docs/rendering.md "Scene scale"); not part of the camera math
  double scene_radius = 0;
};

// WGS84 geodetic (degrees, metres) → ECEF metres.
glm::dvec3 geodetic_to_ecef(double lon, double lat, double height);

// The inverse of a rigid (rotation + translation) matrix such as root.transform.
glm::dmat4 invert_rigid(const glm::dmat4& m);

// A camera at `eye` (root frame) looking along heading/pitch (degrees): steps 2-4 of
// docs/rendering.md.
FrameCamera camera_at(const glm::dvec3& eye, double heading, double pitch, double fov, int width, int height);

// root_transform: tileset.json root.transform (root frame → ECEF).
FrameCamera make_camera(const Camera& camera, const glm::dmat4& root_transform, int width, int height);

// The bbox camera (server only): heading 0, pitch -45, the larger side fills the view,
// aimed at the ground under the bbox centre (`ground`: tileset.json extras.merian_ground;
// null or flat, height 0).
FrameCamera make_bbox_camera(const double bbox[4], double fov, const glm::dmat4& root_transform, int width,
                             int height, const merian::Ground* ground = nullptr);

// glTF y-up → 3D Tiles z-up: (x, y, z) → (x, -z, y).
glm::dmat4 y_up_to_z_up();

}  // namespace merian::render
