// `smd-client bench`: a load generator for a live server. Closed loop (N callers, each
// sending its next call when the last one finished) or open loop (calls started at a
// fixed rate whatever the answers), over a mix of requests used round-robin; reports
// counts, errors by status code, throughput and latency percentiles.
//
//   LoadTestReport r = RunLoadTest(connection, mix, options);
//   std::printf("%s", r.Table().c_str());
#ifndef SMD_CLIENT_LOAD_TEST_H_
#define SMD_CLIENT_LOAD_TEST_H_

#include <map>
#include <string>
#include <vector>

#include "client/connection.h"
#include "smd/v1/smd.pb.h"

namespace smd::client {

struct LoadTestOptions {
  int concurrency = 0;  // closed loop with this many callers (> 0), or
  double rate = 0;      // open loop at this many calls per second (> 0)
  int requests = 0;     // calls in all (> 0)
};

struct Percentiles {
  double p50 = 0, p90 = 0, p99 = 0, max = 0;  // seconds; 0 with no samples
};

struct LoadTestReport {
  std::string mode;     // "closed" or "open"
  int concurrency = 0;  // closed loop
  double rate = 0;      // open loop, calls/s asked for
  int requests = 0;     // calls made
  int ok = 0;
  int retried = 0;  // OK calls that needed more than one attempt (a replica failed mid-call)
  std::map<std::string, int> errors;  // gRPC code name -> calls that ended with it
  double wall_seconds = 0;
  double calls_per_second = 0;   // completed OK calls / wall time
  double frames_per_second = 0;  // frames of OK calls / wall time
  Percentiles latency;           // start of call to end of stream, OK calls
  Percentiles first_chunk;       // start of call to the first MotionChunk, OK calls
  Percentiles accepted;          // start of call to Accepted, OK calls

  std::string Table() const;
  std::string Json() const;  // the same numbers, seconds as seconds
};

// REQUIRES: !mix.empty(), options.requests > 0, exactly one of concurrency and rate > 0.
LoadTestReport RunLoadTest(const Connection& connection, const std::vector<v1::GenerateMotionRequest>& mix,
                           const LoadTestOptions& options);

}  // namespace smd::client

#endif  // SMD_CLIENT_LOAD_TEST_H_
