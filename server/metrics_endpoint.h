// The HTTP side of metrics: prometheus-cpp's Exposer answers GET /metrics with a registry
// in the Prometheus text format, on its own port so that scraping never competes with
// gRPC traffic. Anything else is 404. The Exposer adds its own exposer_* metrics (bytes
// sent, scrapes, scrape latency) to the same page.
//
//   MetricsEndpoint endpoint(metrics.registry, [&] { metrics.queued_requests.Set(Queued()); });
//   SMD_ASSIGN_OR_RETURN(int port, endpoint.Start("0.0.0.0:9464"));
//   ...
//   endpoint.Stop();
//
// Start and Stop are called from one thread (main); scrapes run on the Exposer's own two
// threads, which call `before_collect` and collect the registry, possibly concurrently.
#ifndef SMD_SERVER_METRICS_ENDPOINT_H_
#define SMD_SERVER_METRICS_ENDPOINT_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace prometheus {
class Exposer;
class Registry;
}  // namespace prometheus

namespace smd::server {

class MetricsEndpoint {
 public:
  // Every scrape runs `before_collect` (may be empty), then serves `registry`: the hook
  // sets the values read at scrape time, such as the scheduler's load gauges. It must be
  // thread-safe and outlive Stop().
  MetricsEndpoint(std::shared_ptr<prometheus::Registry> registry, std::function<void()> before_collect);
  ~MetricsEndpoint();  // Stop()
  MetricsEndpoint(const MetricsEndpoint&) = delete;
  MetricsEndpoint& operator=(const MetricsEndpoint&) = delete;

  // Listens on "host:port" (an IPv4 address or a host name; port 0 picks a free one) and
  // returns the port: InvalidArgument for an address that is not host:port or is IPv6
  // (Debian's civetweb, under the Exposer, is built without it), Unavailable when it
  // cannot listen there. REQUIRES: not started, or stopped since.
  absl::StatusOr<int> Start(const std::string& address);
  // Stops listening and waits for scrapes in flight; a no-op when not started. Takes up to
  // 2 s: civetweb's accept loop notices the stop between polls of that length.
  void Stop();

 private:
  class ScrapeCollectable;

  // Constant after construction. The Exposer holds it weakly, so it is owned here.
  const std::shared_ptr<ScrapeCollectable> collectable_;
  std::unique_ptr<prometheus::Exposer> exposer_;  // null when not listening
};

}  // namespace smd::server

#endif  // SMD_SERVER_METRICS_ENDPOINT_H_
