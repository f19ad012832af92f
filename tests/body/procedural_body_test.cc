#include "core/body/procedural_body.h"
#include "tests/testing/procedural_bodies.h"

#include <algorithm>
#include <array>
#include <string>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/body/body_model.h"
#include "core/body/internal/symmetric_mesh.h"
#include "core/geometry/topology.h"
#include "gtest/gtest.h"

namespace smd {
namespace {

const BodyModel& Body() { return testing::SharedProceduralBody(); }

Vertices Shaped(const BodyModel& body, int component, float value) {
  Vertices v = body.v_template;
  const Eigen::VectorXf d = body.shapedirs.col(component) * value;
  for (int i = 0; i < body.num_vertices(); ++i) {
    v.row(i) += d.segment<3>(3 * i).transpose();
  }
  return v;
}

double Stature(const Vertices& v) {
  return static_cast<double>(v.col(1).maxCoeff() - v.col(1).minCoeff());
}

int ComponentIndex(const BodyModel& body, const std::string& name) {
  for (int c = 0; c < body.num_shape_components(); ++c) {
    if (body.shape_components[c].name == name) return c;
  }
  return -1;
}

// Ray-parity point-in-mesh test: counts crossings of a ray in a fixed, generic
// direction (so that it misses edges and vertices) with the triangles.
bool Inside(const Vertices& v, const Faces& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3141, 0.2718, 0.9119).normalized();
  int crossings = 0;
  for (int t = 0; t < f.rows(); ++t) {
    const Eigen::Vector3d a = v.row(f(t, 0)).cast<double>().transpose();
    const Eigen::Vector3d b = v.row(f(t, 1)).cast<double>().transpose();
    const Eigen::Vector3d c = v.row(f(t, 2)).cast<double>().transpose();
    // Moller-Trumbore.
    const Eigen::Vector3d e1 = b - a, e2 = c - a, h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double w = dir.dot(q) / det;
    if (w < 0 || u + w > 1) continue;
    if (e2.dot(q) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

TEST(ProceduralBody, BuildsAValidModelWithSmplSkeleton) {
  const BodyModel& body = Body();
  EXPECT_TRUE(ValidateBodyModel(body).ok()) << ValidateBodyModel(body);
  EXPECT_EQ(body.id, "smd-procedural-v1");
  ASSERT_EQ(body.num_joints(), 24);
  EXPECT_EQ(body.joint_names[0], "pelvis");
  EXPECT_EQ(body.joint_names[9], "spine3");
  EXPECT_EQ(body.joint_names[23], "right_hand");
  const std::vector<int> smpl_parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8,
                                         9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
  EXPECT_EQ(body.parents, smpl_parents);
  for (int j = 0; j < 24; ++j) {
    const std::string& name = body.joint_names[j];
    const std::string& mirror = body.joint_names[body.joint_mirror[j]];
    if (name.rfind("left_", 0) == 0) {
      EXPECT_EQ(mirror, "right_" + name.substr(5));
    } else if (name.rfind("right_", 0) == 0) {
      EXPECT_EQ(mirror, "left_" + name.substr(6));
    } else {
      EXPECT_EQ(mirror, name);
    }
  }
  EXPECT_GE(body.num_shape_components(), 10);
  EXPECT_EQ(body.posedirs.cols(), 0);
}

TEST(ProceduralBody, TemplateIsOneClosedGenusZeroManifold) {
  const BodyModel& body = Body();
  EXPECT_GE(body.num_vertices(), 6000);
  EXPECT_LE(body.num_vertices(), 8000);
  const TopologyReport r = AnalyzeTopology(body.TemplateMesh());
  EXPECT_EQ(r.components, 1) << r.ToString();
  EXPECT_TRUE(r.closed_manifold()) << r.ToString();
  EXPECT_EQ(r.euler_characteristic, 2) << r.ToString();
  EXPECT_EQ(r.isolated_vertices, 0);
  EXPECT_EQ(body_internal::CountNonManifoldVertices(body.faces, body.num_vertices()), 0);
}

TEST(ProceduralBody, FacesPointOutward) {
  // Divergence theorem: the signed volume of a closed outward mesh is positive, and a
  // human body's is 0.05-0.10 m^3.
  const BodyModel& body = Body();
  double volume = 0;
  for (int t = 0; t < body.faces.rows(); ++t) {
    const Eigen::Vector3d a = body.v_template.row(body.faces(t, 0)).cast<double>();
    const Eigen::Vector3d b = body.v_template.row(body.faces(t, 1)).cast<double>();
    const Eigen::Vector3d c = body.v_template.row(body.faces(t, 2)).cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  EXPECT_GT(volume, 0.045);
  EXPECT_LT(volume, 0.10);
}

TEST(ProceduralBody, TemplateIsExactlySymmetric) {
  const BodyModel& body = Body();
  const int n = body.num_vertices();
  ASSERT_EQ(static_cast<int>(body.vertex_mirror.size()), n);
  for (int v = 0; v < n; ++v) {
    const int m = body.vertex_mirror[v];
    ASSERT_GE(m, 0);
    ASSERT_LT(m, n);
    EXPECT_EQ(body.vertex_mirror[m], v);
    EXPECT_NEAR(body.v_template(m, 0), -body.v_template(v, 0), 1e-6f);
    EXPECT_NEAR(body.v_template(m, 1), body.v_template(v, 1), 1e-6f);
    EXPECT_NEAR(body.v_template(m, 2), body.v_template(v, 2), 1e-6f);
  }
  // The mirror of every face (reversed, as reflection flips orientation) is a face.
  std::vector<std::array<int, 3>> faces, mirrored;
  auto canonical = [](std::array<int, 3> t) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  for (int t = 0; t < body.faces.rows(); ++t) {
    faces.push_back(canonical({body.faces(t, 0), body.faces(t, 1), body.faces(t, 2)}));
    mirrored.push_back(canonical({body.vertex_mirror[body.faces(t, 0)],
                                  body.vertex_mirror[body.faces(t, 2)],
                                  body.vertex_mirror[body.faces(t, 1)]}));
  }
  std::sort(faces.begin(), faces.end());
  std::sort(mirrored.begin(), mirrored.end());
  EXPECT_EQ(faces, mirrored);
}

TEST(ProceduralBody, SkinningWeightsAreSmoothPartitionsOfUnity) {
  const BodyModel& body = Body();
  ASSERT_EQ(body.weights.rows(), body.num_vertices());
  ASSERT_EQ(body.weights.cols(), 24);
  const std::vector<int>& jm = body.joint_mirror;
  for (int v = 0; v < body.num_vertices(); ++v) {
    EXPECT_GE(body.weights.row(v).minCoeff(), 0.0f);
    EXPECT_NEAR(body.weights.row(v).sum(), 1.0f, 1e-5f);
    for (int j = 0; j < 24; ++j) {
      EXPECT_EQ(body.weights(body.vertex_mirror[v], jm[j]), body.weights(v, j));
    }
  }
  // Locality: a vertex never follows a bone far from it. Bone j runs from joint j to
  // each of its children (leaves: the joint itself); 25 cm covers the flesh around any
  // bone (the chest's half-width is 17 cm, and spine weights spread a few cm past
  // their slice of the trunk).
  const Eigen::MatrixXf joints = Eigen::MatrixXf(body.j_regressor) * body.v_template;
  auto segment_distance = [](const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                             const Eigen::Vector3f& b) {
    const Eigen::Vector3f ab = b - a;
    const float t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.f, 1.f) : 0.f;
    return (a + t * ab - p).norm();
  };
  for (int v = 0; v < body.num_vertices(); ++v) {
    const Eigen::Vector3f p = body.v_template.row(v).transpose();
    for (int j = 0; j < 24; ++j) {
      if (body.weights(v, j) < 0.01f) continue;
      const Eigen::Vector3f a = joints.row(j).transpose();
      float d = (p - a).norm();
      for (int c = 0; c < 24; ++c) {
        if (body.parents[c] == j) d = std::min(d, segment_distance(p, a, joints.row(c).transpose()));
      }
      EXPECT_LT(d, 0.25f) << "vertex " << v << " follows " << body.joint_names[j];
    }
  }
  const int left_wrist = 20, left_hip = 1;
  for (int v = 0; v < body.num_vertices(); ++v) {
    if (body.weights(v, left_wrist) > 0.01f) {
      EXPECT_EQ(body.weights(v, left_hip), 0.0f);
    }
  }
}

TEST(ProceduralBody, RegressedJointsAreInsideAndSymmetric) {
  const BodyModel& body = Body();
  ASSERT_EQ(body.j_regressor.rows(), 24);
  ASSERT_EQ(body.j_regressor.cols(), body.num_vertices());
  const Eigen::MatrixXf dense = Eigen::MatrixXf(body.j_regressor);
  EXPECT_GE(dense.minCoeff(), 0.0f);
  const Eigen::MatrixXf joints = dense * body.v_template;  // [24, 3]
  for (int j = 0; j < 24; ++j) {
    EXPECT_NEAR(dense.row(j).sum(), 1.0f, 1e-5f);
    const Eigen::Vector3d p = joints.row(j).cast<double>().transpose();
    EXPECT_TRUE(Inside(body.v_template, body.faces, p)) << body.joint_names[j];
    // Not on the surface either: at least 5 mm from every vertex.
    double nearest = 1e9;
    for (int v = 0; v < body.num_vertices(); ++v) {
      nearest = std::min(nearest, (body.v_template.row(v).cast<double>().transpose() - p).norm());
    }
    EXPECT_GT(nearest, 0.005) << body.joint_names[j];
    const int m = body.joint_mirror[j];
    EXPECT_NEAR(joints(m, 0), -joints(j, 0), 1e-5f) << body.joint_names[j];
    EXPECT_NEAR(joints(m, 1), joints(j, 1), 1e-5f);
    EXPECT_NEAR(joints(m, 2), joints(j, 2), 1e-5f);
  }
  // A sensible skeleton: the head above the neck above the pelvis above the knees, the
  // left wrist far out at +X, the toes in front of the ankles (+Z).
  EXPECT_GT(joints(15, 1), joints(12, 1));
  EXPECT_GT(joints(12, 1), joints(0, 1));
  EXPECT_GT(joints(0, 1), joints(4, 1));
  EXPECT_GT(joints(20, 0), 0.6f);
  EXPECT_GT(joints(10, 2), joints(7, 2));
}

TEST(ProceduralBody, StatureMatchesItsComponent) {
  const BodyModel& body = Body();
  const double rest = Stature(body.v_template);
  EXPECT_GE(rest, 1.60);
  EXPECT_LE(rest, 1.80);
  const int c = ComponentIndex(body, "stature");
  ASSERT_GE(c, 0);
  const ShapeComponent& sc = body.shape_components[c];
  EXPECT_NEAR(Stature(Shaped(body, c, sc.min_value)), 1.45, 0.01);
  EXPECT_NEAR(Stature(Shaped(body, c, sc.max_value)), 2.05, 0.01);
  double previous = 0;
  for (int i = 0; i <= 24; ++i) {
    const float value = sc.min_value + (sc.max_value - sc.min_value) * i / 24.0f;
    const double s = Stature(Shaped(body, c, value));
    EXPECT_GT(s, previous) << value;
    previous = s;
  }
}

TEST(ProceduralBody, ComponentsAreDocumentedAndCoverTheBrief) {
  const BodyModel& body = Body();
  ASSERT_EQ(static_cast<int>(body.shape_components.size()), body.num_shape_components());
  for (const char* name : {"stature", "mass", "shoulder_width", "hip_width", "leg_length",
                           "arm_length", "sex", "head_size"}) {
    EXPECT_GE(ComponentIndex(body, name), 0) << name;
  }
  for (const ShapeComponent& sc : body.shape_components) {
    EXPECT_FALSE(sc.description.empty()) << sc.name;
    EXPECT_LT(sc.min_value, sc.max_value) << sc.name;
  }
}

TEST(ProceduralBody, ShapeDirectionsAreSymmetricAndNonTrivial) {
  const BodyModel& body = Body();
  for (int c = 0; c < body.num_shape_components(); ++c) {
    EXPECT_GT(body.shapedirs.col(c).cwiseAbs().maxCoeff(), 0.005f)
        << body.shape_components[c].name;
    for (int v = 0; v < body.num_vertices(); ++v) {
      const int m = body.vertex_mirror[v];
      EXPECT_EQ(body.shapedirs(3 * m, c), -body.shapedirs(3 * v, c));
      EXPECT_EQ(body.shapedirs(3 * m + 1, c), body.shapedirs(3 * v + 1, c));
      EXPECT_EQ(body.shapedirs(3 * m + 2, c), body.shapedirs(3 * v + 2, c));
    }
  }
}

TEST(ProceduralBody, ShapedBodiesKeepTheirProportionsAtTheRangeEnds) {
  // Every component's extremes stay a plausible human: stature within 1.40-2.10 m,
  // feet on the ground, no vertex moved more than 40 cm (the crown at 2.05 m).
  const BodyModel& body = Body();
  for (int c = 0; c < body.num_shape_components(); ++c) {
    const ShapeComponent& sc = body.shape_components[c];
    for (float value : {sc.min_value, sc.max_value}) {
      const Vertices v = Shaped(body, c, value);
      EXPECT_GT(Stature(v), 1.40) << sc.name << "=" << value;
      EXPECT_LT(Stature(v), 2.10) << sc.name << "=" << value;
      EXPECT_NEAR(v.col(1).minCoeff(), 0.0f, 0.01f) << sc.name << "=" << value;
      EXPECT_LT((v - body.v_template).rowwise().norm().maxCoeff(), 0.40f) << sc.name;
    }
  }
}

TEST(ProceduralBody, IsDeterministic) {
  const BodyModel& a = Body();
  auto b = BuildProceduralBody();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a.v_template, b->v_template);
  EXPECT_EQ(a.faces, b->faces);
  EXPECT_EQ(a.shapedirs, b->shapedirs);
  EXPECT_EQ(a.weights, b->weights);
  EXPECT_EQ(Eigen::MatrixXf(a.j_regressor), Eigen::MatrixXf(b->j_regressor));
  EXPECT_EQ(a.vertex_mirror, b->vertex_mirror);
}

TEST(ProceduralBody, RejectsAbsurdResolution) {
  ProceduralBodyOptions options;
  options.target_vertices = 10;
  EXPECT_EQ(BuildProceduralBody(options).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
