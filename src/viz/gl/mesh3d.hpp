#pragma once
// Triangle meshes built in code for the 3-D scenes: positions, outward normals and a colour per
// vertex, three vertices per triangle, counter-clockwise seen from outside (so back-face culling
// keeps the outside). Plain CPU data, so geometry is testable without GL.

#include "viz/gl/rgba_image.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace forearm::viz {

struct Vertex3D {
  float position[3];
  float normal[3];
  Rgba8 colour;
};
static_assert(sizeof(Vertex3D) == 28, "Vertex3D is uploaded as-is");

struct Mesh3D {
  std::vector<Vertex3D> vertices;  // a triangle list

  std::size_t triangle_count() const { return vertices.size() / 3; }
};

// Axis-aligned box with the given centre and half extents (flat-shaded faces).
void add_box(Mesh3D& mesh, const Eigen::Vector3f& centre, const Eigen::Vector3f& half_extents,
             Rgba8 colour);

// A capsule: a cylinder of `radius` from a to b closed by hemispheres (smooth normals).
// `segments` around the axis, `rings` per hemisphere.
void add_capsule(Mesh3D& mesh, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius,
                 Rgba8 colour, int segments = 20, int rings = 5);

// A closed (flat-capped) cylinder from a (radius_a) to b (radius_b); a taper gives a cone frustum.
void add_cylinder(Mesh3D& mesh, const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius_a,
                  float radius_b, Rgba8 colour, int segments = 32);

// Axis-aligned bounds of `mesh` after `transform` (min, max).
void transformed_bounds(const Mesh3D& mesh, const Eigen::Isometry3f& transform,
                        Eigen::Vector3f& min_out, Eigen::Vector3f& max_out);

}  // namespace forearm::viz
