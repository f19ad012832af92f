// The HTTP side of metrics: GET /metrics answers with `render()` in the Prometheus text
// format, on its own port so that scraping never competes with gRPC traffic. Anything
// else is 404.
//
//   MetricsEndpoint endpoint([&] { return metrics.registry.Render(); });
//   SMD_ASSIGN_OR_RETURN(int port, endpoint.Start("0.0.0.0:9464"));
//   ...
//   endpoint.Stop();
#ifndef SMD_SERVER_METRICS_ENDPOINT_H_
#define SMD_SERVER_METRICS_ENDPOINT_H_

#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"

namespace httplib {
class Server;
}

namespace smd::server {

class MetricsEndpoint {
 public:
  explicit MetricsEndpoint(std::function<std::string()> render);
  ~MetricsEndpoint();  // Stop()

  // Listens on "host:port" (port 0 picks a free one) and returns the port, or why not.
  absl::StatusOr<int> Start(const std::string& address);
  void Stop();

 private:
  std::function<std::string()> render_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_METRICS_ENDPOINT_H_
