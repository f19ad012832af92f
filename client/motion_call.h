// One GenerateMotion call run to its end: the Accepted / Progress / MotionChunk / Done
// stream reassembled into whole arrays, with the times a load test reports.
//
//   SMD_ASSIGN_OR_RETURN(StreamedMotion m, RunGenerateMotion(connection, request, on_progress));
#ifndef SMD_CLIENT_MOTION_CALL_H_
#define SMD_CLIENT_MOTION_CALL_H_

#include <functional>
#include <vector>

#include "absl/status/statusor.h"
#include "client/connection.h"
#include "smd/v1/smd.grpc.pb.h"

namespace smd::client {

struct StreamedMotion {
  int frames = 0;
  // Frame-major float32 arrays as the chunks carried them: [F, 3], [F, 3], [F, N, 3] and
  // [F, J, 3]; empty when the request did not ask for them.
  std::vector<float> root_rotation, root_translation, vertices, joints;
  v1::Accepted accepted;
  v1::Done done;
  // Seconds from the start of the call to Accepted, to the first MotionChunk, and to the
  // end of the stream.
  double accepted_seconds = 0, first_chunk_seconds = 0, total_seconds = 0;
  int attempts = 1;  // calls made: more than 1 when a replica failed mid-call
};

// Runs `request` (float32 vertices; the server's default otherwise), sent again on
// UNAVAILABLE as kRetryPolicy says (client/connection.h); the times are those of the
// last attempt. `on_progress`, if set, sees every Progress message. Errors: the last
// call's status through FromCall, or INTERNAL when the stream breaks its contract
// (chunks out of order, no Done, the wrong number of frames).
absl::StatusOr<StreamedMotion> RunGenerateMotion(
    const Connection& connection, const v1::GenerateMotionRequest& request,
    const std::function<void(const v1::Progress&)>& on_progress = nullptr);

}  // namespace smd::client

#endif  // SMD_CLIENT_MOTION_CALL_H_
