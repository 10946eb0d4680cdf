#include "viz/gl/mesh3d.hpp"

#include <cmath>
#include <limits>

namespace forearm::viz {

namespace {

using Eigen::Vector3f;

constexpr float kTwoPi = 6.28318530717958647692f;

void push(Mesh3D& mesh, const Vector3f& p, const Vector3f& n, Rgba8 colour) {
  mesh.vertices.push_back({{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, colour});
}

// One ring of a solid of revolution: a point at `axial` along the axis from the base point,
// `radius` from the axis, its normal `axial_normal` along the axis plus `radial_normal` outwards.
struct ProfilePoint {
  float axial, radius, axial_normal, radial_normal;
};

// Sweeps the profile (ordered from the base towards the tip) around the axis from `base` along
// unit `axis`. With u × v = axis the quads below are counter-clockwise seen from outside.
void add_lathe(Mesh3D& mesh, const Vector3f& base, const Vector3f& axis,
               const std::vector<ProfilePoint>& profile, Rgba8 colour, int segments) {
  const Vector3f u = axis.unitOrthogonal();
  const Vector3f v = axis.cross(u);
  auto point = [&](const ProfilePoint& p, int j, Vector3f& pos, Vector3f& normal) {
    const float angle = kTwoPi * float(j % segments) / float(segments);
    const Vector3f radial = std::cos(angle) * u + std::sin(angle) * v;
    pos = base + p.axial * axis + p.radius * radial;
    normal = (p.axial_normal * axis + p.radial_normal * radial).normalized();
  };
  for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
    for (int j = 0; j < segments; ++j) {
      Vector3f p00, n00, p01, n01, p10, n10, p11, n11;
      point(profile[k], j, p00, n00);
      point(profile[k], j + 1, p01, n01);
      point(profile[k + 1], j, p10, n10);
      point(profile[k + 1], j + 1, p11, n11);
      // Skip the zero-area triangle where a ring has collapsed to the axis (caps, poles).
      if (profile[k].radius > 0) {
        push(mesh, p00, n00, colour);
        push(mesh, p01, n01, colour);
        push(mesh, p11, n11, colour);
      }
      if (profile[k + 1].radius > 0) {
        push(mesh, p00, n00, colour);
        push(mesh, p11, n11, colour);
        push(mesh, p10, n10, colour);
      }
    }
  }
}

}  // namespace

void add_box(Mesh3D& mesh, const Vector3f& centre, const Vector3f& half, Rgba8 colour) {
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      Vector3f n = Vector3f::Zero();
      n[axis] = sign;
      // s × t = n, so the corners below run counter-clockwise seen from outside.
      Vector3f s = Vector3f::Zero(), t = Vector3f::Zero();
      s[(axis + 1) % 3] = 1.0f;
      t[(axis + 2) % 3] = sign;
      const Vector3f c = centre + n.cwiseProduct(half);
      const Vector3f hs = s.cwiseProduct(half), ht = t.cwiseProduct(half);
      const Vector3f corners[4] = {c - hs - ht, c + hs - ht, c + hs + ht, c - hs + ht};
      for (int i : {0, 1, 2, 0, 2, 3}) push(mesh, corners[i], n, colour);
    }
  }
}

void add_capsule(Mesh3D& mesh, const Vector3f& a, const Vector3f& b, float radius, Rgba8 colour,
                 int segments, int rings) {
  const Vector3f axis = (b - a).normalized();
  const float length = (b - a).norm();
  std::vector<ProfilePoint> profile;
  for (int i = 0; i <= rings; ++i) {  // the hemisphere around a, from its pole to the equator
    const float theta = -kTwoPi / 4 + (kTwoPi / 4) * float(i) / float(rings);
    profile.push_back({radius * std::sin(theta), i == 0 ? 0.0f : radius * std::cos(theta),
                       std::sin(theta), std::cos(theta)});
  }
  for (int i = 0; i <= rings; ++i) {  // the hemisphere around b, from the equator to its pole
    const float theta = (kTwoPi / 4) * float(i) / float(rings);
    profile.push_back({length + radius * std::sin(theta),
                       i == rings ? 0.0f : radius * std::cos(theta), std::sin(theta),
                       std::cos(theta)});
  }
  add_lathe(mesh, a, axis, profile, colour, segments);
}

void add_cylinder(Mesh3D& mesh, const Vector3f& a, const Vector3f& b, float radius_a,
                  float radius_b, Rgba8 colour, int segments) {
  const Vector3f axis = (b - a).normalized();
  const float length = (b - a).norm();
  // The rim points appear twice, with the cap's and with the side's normal: sharp edges.
  const std::vector<ProfilePoint> profile = {{0, 0, -1, 0},
                                             {0, radius_a, -1, 0},
                                             {0, radius_a, 0, 1},
                                             {length, radius_b, 0, 1},
                                             {length, radius_b, 1, 0},
                                             {length, 0, 1, 0}};
  add_lathe(mesh, a, axis, profile, colour, segments);
}

void transformed_bounds(const Mesh3D& mesh, const Eigen::Isometry3f& transform, Vector3f& min_out,
                        Vector3f& max_out) {
  min_out = Vector3f::Constant(std::numeric_limits<float>::infinity());
  max_out = -min_out;
  for (const Vertex3D& v : mesh.vertices) {
    const Vector3f p = transform * Vector3f(v.position[0], v.position[1], v.position[2]);
    min_out = min_out.cwiseMin(p);
    max_out = max_out.cwiseMax(p);
  }
}

}  // namespace forearm::viz
