// GET /metrics of a test's smd-server, parsed into {"name{labels}": value}.
#ifndef SMD_TESTS_SERVER_METRICS_SCRAPE_H_
#define SMD_TESTS_SERVER_METRICS_SCRAPE_H_

#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <httplib.h>

namespace smd::testing {

// GET /metrics parsed into {"name{labels}": value}. The page is prometheus-cpp's text
// format (labels in name order, no timestamps); this client asks for no compression.
inline std::map<std::string, double> Scrape(int port) {
  httplib::Client client("127.0.0.1", port);
  httplib::Result response = client.Get("/metrics");
  std::map<std::string, double> values;
  if (!response || response->status != 200) {
    ADD_FAILURE() << "GET /metrics on port " << port << " failed";
    return values;
  }
  // prometheus-cpp 1.0.1 sends "text/plain; charset=utf-8", without "version=0.0.4":
  // Prometheus reads text/plain as the 0.0.4 text format.
  EXPECT_EQ(response->get_header_value("Content-Type").rfind("text/plain", 0), 0u)
      << response->get_header_value("Content-Type");
  std::istringstream lines(response->body);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.rfind(' ');
    values[line.substr(0, space)] = std::stod(line.substr(space + 1));
  }
  return values;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_SERVER_METRICS_SCRAPE_H_
