// From what a user typed to a GenerateMotionRequest, and from the streamed answer to a
// MeshMotion that core/export writes.
//
//   SMD_ASSIGN_OR_RETURN(v1::GenerateMotionRequest r, BuildRequest(args, info));
//   ...
//   SMD_ASSIGN_OR_RETURN(MeshMotion m, ToMeshMotion(streamed, body, info.fps()));
#ifndef SMD_CLIENT_MOTION_REQUEST_H_
#define SMD_CLIENT_MOTION_REQUEST_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "client/motion_call.h"
#include "core/motion/mesh_motion.h"
#include "smd/v1/smd.pb.h"

namespace smd::client {

inline constexpr double kDefaultSeconds = 4.0;

struct MotionRequestArgs {
  // The body: a mesh file in the model's topology (.obj or .ply, any pose), or shape
  // parameters ("stature=1.5,mass=-1" by ModelInfo's component names, or "1.5,0,-1" in
  // order); neither: the model's template body.
  std::string mesh;
  std::string shape;
  std::string text;    // exactly one of text and action
  std::string action;
  int frames = 0;      // at most one of frames and seconds; neither: kDefaultSeconds
  double seconds = 0;
  std::optional<uint64_t> seed;
  std::string sampler;  // "ddpm", "ddim" or empty (the model's default)
  int steps = 0;
  std::optional<float> guidance_dynamic, guidance_shape;
  bool vertices = true;  // outputs wanted
  bool joints = true;
};

// INVALID_ARGUMENT naming the flag: both or neither of text and action, both frames and
// seconds, an unknown sampler or shape component, a malformed shape value, or a mesh
// whose vertex count is not the model's (ModelInfo.num_vertices); mesh file errors name
// the file. `body` is GetBody's reply, used when neither mesh nor shape is given.
absl::StatusOr<v1::GenerateMotionRequest> BuildRequest(const MotionRequestArgs& args,
                                                       const v1::ModelInfo& info,
                                                       const v1::Body& body);

// The streamed motion as a MeshMotion: faces, skeleton and rest joints from `body`,
// `fps` frames per second. INVALID_ARGUMENT if the streamed arrays do not match the body
// (vertex or joint counts) or carry no vertices.
absl::StatusOr<MeshMotion> ToMeshMotion(const StreamedMotion& motion, const v1::Body& body, double fps);

}  // namespace smd::client

#endif  // SMD_CLIENT_MOTION_REQUEST_H_
