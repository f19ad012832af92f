// GET /metrics of a test's smd-server, parsed into {"name{labels}": value}.
#ifndef SMD_TESTS_SERVER_METRICS_SCRAPE_H_
#define SMD_TESTS_SERVER_METRICS_SCRAPE_H_

#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <httplib.h>

namespace smd::testing {

// GET /metrics parsed into {"name{labels}": value}.
inline std::map<std::string, double> Scrape(int port) {
  httplib::Client client("127.0.0.1", port);
  httplib::Result response = client.Get("/metrics");
  std::map<std::string, double> values;
  if (!response || response->status != 200) {
    ADD_FAILURE() << "GET /metrics on port " << port << " failed";
    return values;
  }
  EXPECT_NE(response->get_header_value("Content-Type").find("text/plain; version=0.0.4"), std::string::npos);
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
