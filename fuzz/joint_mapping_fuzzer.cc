// Fuzzes the retarget mapping parser (core/motion/joint_mapping.h) and its resolution
// against a small BVH skeleton and SMPL's joint names: any text either fails with a Status
// or gives a mapping with perpendicular unit axes, sorted targets and non-empty
// alternatives; resolving it either fails with a Status or gives in-range indices and a
// rotation as the axis change.
#include <cmath>
#include <cstdint>

#include "core/body/body_model.h"
#include "core/motion/bvh.h"
#include "core/motion/joint_mapping.h"
#include "fuzz/fuzz_util.h"

namespace {

constexpr char kSkeleton[] = R"(HIERARCHY
ROOT hip
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT abdomen
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT head
    {
      OFFSET 0 20 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 5 0
      }
    }
  }
  JOINT lThigh
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -40 0
    }
  }
}
MOTION
Frames: 1
Frame Time: 0.05
0 90 0 0 0 0 0 0 0 0 0 0 0 0 0
)";

struct Fixture {
  smd::BvhMotion bvh;
  smd::BodyModel body;
};

const Fixture& GetFixture() {
  static const Fixture* fixture = [] {
    auto* f = new Fixture;
    f->bvh = *smd::ParseBvh(kSkeleton, "skeleton.bvh");
    f->body.id = "fuzz-body";
    f->body.joint_names = {"pelvis", "spine1", "head", "left_hip"};
    f->body.parents = {-1, 0, 1, 0};
    return f;
  }();
  return *fixture;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  absl::StatusOr<smd::JointMapping> m =
      smd::ParseJointMapping(smd::fuzz::AsText(data, size), "fuzz.json");
  if (!m.ok()) return 0;
  SMD_FUZZ_CHECK(std::abs(m->source_up.norm() - 1) < 1e-9 &&
                     std::abs(m->source_forward.norm() - 1) < 1e-9,
                 "unit axes");
  SMD_FUZZ_CHECK(std::abs(m->source_up.dot(m->source_forward)) < 1e-9, "perpendicular axes");
  SMD_FUZZ_CHECK(!m->joints.empty(), "a mapping maps joints");
  for (size_t i = 0; i < m->joints.size(); ++i) {
    SMD_FUZZ_CHECK(!m->joints[i].second.empty(), "alternatives are non-empty");
    SMD_FUZZ_CHECK(i == 0 || m->joints[i - 1].first < m->joints[i].first, "sorted targets");
  }
  const Fixture& f = GetFixture();
  absl::StatusOr<smd::ResolvedJointMapping> r = smd::ResolveJointMapping(*m, f.bvh, f.body);
  if (!r.ok()) return 0;
  SMD_FUZZ_CHECK(r->source_of_target.size() == f.body.joint_names.size(), "one entry per joint");
  for (int s : r->source_of_target) {
    SMD_FUZZ_CHECK(s >= -1 && s < static_cast<int>(f.bvh.joints.size()), "source index range");
  }
  SMD_FUZZ_CHECK(std::abs(r->source_to_target.determinant() - 1) < 1e-9, "a rotation");
  return 0;
}
