#include "camera.h"

#include <algorithm>
#include <cmath>

#include <GeographicLib/Geocentric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace merian::render {

FrameCamera camera_at(const glm::dvec3& eye, double heading_deg, double pitch_deg, double fov, int width,
                      int height) {
  FrameCamera c;
  const double h = glm::radians(heading_deg), p = glm::radians(pitch_deg);
  c.eye = eye;
  c.forward = glm::dvec3(std::sin(h) * std::cos(p), std::cos(h) * std::cos(p), std::sin(p));
  glm::dvec3 right;
  if (std::abs(std::abs(pitch_deg) - 90.0) < 1e-9) {
    right = glm::dvec3(std::cos(h), -std::sin(h), 0.0);
  } else {
    right = glm::normalize(glm::cross(c.forward, glm::dvec3(0, 0, 1)));
  }
  const glm::dvec3 up = glm::cross(right, c.forward);
  c.view = glm::lookAtRH(eye, eye + c.forward, up);
  c.near = std::max(1.0, eye.z / 1000.0);
  c.far = c.near * 1e5;
  c.fov = fov;
  c.width = std::max(width, 1);
  c.height = std::max(height, 1);
  // No far plane (docs/rendering.md "Camera" step 4): shadow volumes extruded to
  // infinity must project with the same matrix as the scene, or their depths
  // drift from the ground's and long false shadows appear far away.
  c.projection = glm::tweakedInfinitePerspective(glm::radians(fov), double(c.width) / double(c.height), c.near,
                                                 kInfiniteEpsilon);
  return c;
}

namespace {

glm::dvec3 to_root(double lon, double lat, double height, const glm::dmat4& root_inverse) {
  return glm::dvec3(root_inverse * glm::dvec4(geodetic_to_ecef(lon, lat, height), 1.0));
}

}  // namespace

glm::dvec3 geodetic_to_ecef(double lon, double lat, double height) {
  double x, y, z;
  GeographicLib::Geocentric::WGS84().Forward(lat, lon, height, x, y, z);
  return {x, y, z};
}

glm::dmat4 invert_rigid(const glm::dmat4& m) {
  const glm::dmat3 rt = glm::transpose(glm::dmat3(m));
  const glm::dvec3 t = -(rt * glm::dvec3(m[3]));
  glm::dmat4 r(rt);
  r[3] = glm::dvec4(t, 1.0);
  return r;
}

glm::dmat4 y_up_to_z_up() {
  // Columns are the images of the glTF axes: x → x, y → z, z → -y.
  return glm::dmat4(1, 0, 0, 0,  0, 0, 1, 0,  0, -1, 0, 0,  0, 0, 0, 1);
}

FrameCamera make_camera(const Camera& camera, const glm::dmat4& root_transform, int width, int height) {
  const glm::dvec3 eye = to_root(camera.lon, camera.lat, camera.height, invert_rigid(root_transform));
  return camera_at(eye, camera.heading, camera.pitch, camera.fov, width, height);
}

FrameCamera make_bbox_camera(const double bbox[4], double fov, const glm::dmat4& root_transform, int width,
                             int height, const merian::Ground* ground) {
  const glm::dmat4 inv = invert_rigid(root_transform);
  const double west = bbox[0], south = bbox[1], east = bbox[2], north = bbox[3];
  const double lon = 0.5 * (west + east), lat = 0.5 * (south + north);
  // the terrain's height under the centre (its grid is in the root plane, which the
  // ENU point at height 0 meets within millimetres over a tileset's extent)
  const glm::dvec3 foot = to_root(lon, lat, 0, inv);
  const double h = ground && !ground->flat() ? merian::ground_height(*ground, foot.x, foot.y) : 0.0;
  const glm::dvec3 centre = to_root(lon, lat, h, inv);
  const double dx = glm::length(to_root(east, lat, 0, inv) - to_root(west, lat, 0, inv));
  const double dy = glm::length(to_root(lon, north, 0, inv) - to_root(lon, south, 0, inv));
  const double side = std::max({dx, dy, 1.0});
  const double distance = 0.6 * side / std::tan(glm::radians(fov) / 2);
  const double pitch = -45.0;
  const glm::dvec3 forward(0.0, std::cos(glm::radians(pitch)), std::sin(glm::radians(pitch)));
  return camera_at(centre - forward * distance, 0.0, pitch, fov, width, height);
}

}  // namespace merian::render
