#include "server/metrics_endpoint.h"

#include <dlfcn.h>
#include <pthread.h>

#include <prometheus/collectable.h>
#include <prometheus/exposer.h>
#include <prometheus/metric_family.h>
#include <prometheus/registry.h>

#include <exception>
#include <stdexcept>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

// Debian 12's civetweb (under prometheus-cpp's Exposer) asks for 100 KiB thread stacks
// (its compiled-in USE_STACK_SIZE). glibc places a thread's static TLS on its stack, and
// LibTorch's dependencies hold more static TLS than that leaves room for, so in any
// process that links LibTorch, pthread_create refuses civetweb's threads with EINVAL and
// the Exposer fails to start ("null context when constructing CivetServer"). Stack sizes
// below 1 MiB are raised to 1 MiB here, for every caller: a larger stack only reserves
// address space. The executable exports this definition (server/CMakeLists.txt), so the
// dynamic linker binds civetweb's call to it ahead of libc's.
extern "C" int pthread_attr_setstacksize(pthread_attr_t* attr, size_t size) {
  using Next = int (*)(pthread_attr_t*, size_t);
  static const Next next = reinterpret_cast<Next>(dlsym(RTLD_NEXT, "pthread_attr_setstacksize"));
  constexpr size_t kFloor = size_t{1} << 20;
  return next(attr, size < kFloor ? kFloor : size);
}

namespace smd::server {

// The registry, with the hook run first on every collection.
class MetricsEndpoint::ScrapeCollectable : public prometheus::Collectable {
 public:
  ScrapeCollectable(std::shared_ptr<prometheus::Registry> registry, std::function<void()> before_collect)
      : registry_(std::move(registry)), before_collect_(std::move(before_collect)) {}

  std::vector<prometheus::MetricFamily> Collect() const override {
    if (before_collect_) before_collect_();
    return registry_->Collect();
  }

 private:
  const std::shared_ptr<prometheus::Registry> registry_;
  const std::function<void()> before_collect_;
};

MetricsEndpoint::MetricsEndpoint(std::shared_ptr<prometheus::Registry> registry,
                                 std::function<void()> before_collect)
    : collectable_(std::make_shared<ScrapeCollectable>(std::move(registry), std::move(before_collect))) {}

MetricsEndpoint::~MetricsEndpoint() { Stop(); }

absl::StatusOr<int> MetricsEndpoint::Start(const std::string& address) {
  const size_t colon = address.rfind(':');
  int port = -1;
  if (colon == std::string::npos || colon == 0 || !absl::SimpleAtoi(address.substr(colon + 1), &port) ||
      port < 0 || port > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("metrics address \"", address, "\": expected host:port"));
  }
  if (address.front() == '[') {
    // Debian 12's civetweb is built without IPv6 (mg_check_feature(8) is 0).
    return absl::InvalidArgumentError(
        absl::StrCat("metrics address ", address, ": IPv6 is not supported (civetweb without IPv6)"));
  }
  try {
    // civetweb's "listening_ports" takes host:port as given; it throws when it cannot bind.
    exposer_ = std::make_unique<prometheus::Exposer>(address, /*num_threads=*/2);
    exposer_->RegisterCollectable(collectable_);
    const std::vector<int> ports = exposer_->GetListeningPorts();
    if (ports.empty() || ports.front() <= 0) throw std::runtime_error("no listening port");
    return ports.front();
  } catch (const std::exception& e) {
    exposer_.reset();
    return absl::UnavailableError(absl::StrCat("metrics address ", address, ": could not listen (", e.what(), ")"));
  }
}

void MetricsEndpoint::Stop() { exposer_.reset(); }

}  // namespace smd::server
