// A throwaway CA, a server certificate for 127.0.0.1/localhost and a client certificate,
// made with openssl in a directory of the test process's own.
//
//   const Certificates c = MakeCertificates();
//   ASSERT_TRUE(c.ok) << c.log();
//   // c.dir + "/ca.pem", "/server.pem", "/server.key", "/client.pem", "/client.key"
#ifndef SMD_TESTS_SERVER_TEST_CERTIFICATES_H_
#define SMD_TESTS_SERVER_TEST_CERTIFICATES_H_

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace smd::testing {

struct Certificates {
  std::string dir;
  bool ok = false;
  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  std::string ca() const { return Read(dir + "/ca.pem"); }
  std::string log() const { return Read(dir + "/openssl.log"); }
};

inline Certificates MakeCertificates() {
  static int n = 0;
  Certificates c;
  c.dir = (std::filesystem::temp_directory_path() /
           ("smd_tls_" + std::to_string(getpid()) + "_" + std::to_string(n++))).string();
  std::filesystem::remove_all(c.dir);
  std::filesystem::create_directories(c.dir);
  std::ofstream(c.dir + "/server.ext") << "subjectAltName=DNS:localhost,IP:127.0.0.1\n";
  std::ofstream(c.dir + "/client.ext") << "extendedKeyUsage=clientAuth\n";
  const std::string script =
      "cd '" + c.dir + "' && "
      "openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem -days 2 -subj /CN=smd-test-ca && "
      "openssl req -newkey rsa:2048 -nodes -keyout server.key -out server.csr -subj /CN=localhost && "
      "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out server.pem "
      "-days 2 -extfile server.ext && "
      "openssl req -newkey rsa:2048 -nodes -keyout client.key -out client.csr -subj /CN=smd-test-client && "
      "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out client.pem "
      "-days 2 -extfile client.ext";
  c.ok = std::system(("(" + script + ") > '" + c.dir + "/openssl.log' 2>&1").c_str()) == 0;
  return c;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_SERVER_TEST_CERTIFICATES_H_
