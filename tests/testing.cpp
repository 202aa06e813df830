#include "testing.h"

#include <cmath>

#include <unistd.h>

#include <cstdlib>
#include <random>
#include <stdexcept>

namespace speechface::testing {
namespace fs = std::filesystem;

TempDir::TempDir() {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path candidate = fs::temp_directory_path() /
                         ("speechface-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    if (fs::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder");
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

fs::path shared_data_dir() {
  const char* env = std::getenv("SPEECHFACE_SHARED");
  fs::path dir = env ? fs::path(env) / "data" : fs::path("../shared/data");
  return fs::is_directory(dir) ? fs::canonical(dir) : fs::path{};
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  return sab / std::sqrt(saa * sbb);
}

std::string error_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

}  // namespace speechface::testing

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer's suppressions for every test program (LSan calls this hook): leaks inside
// Debian's libraries, not ours, each with the test that shows it.
// - assimp 5.2.5's FBX reader leaks its parser's tokens when a file is cut mid-way and it
//   throws from inside: CharacterFile.ABrokenFileIsAnErrorNamingIt.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }
#endif
