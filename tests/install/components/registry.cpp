// Linking ppfc::gpsqp (and not ppfc::ipopt) registers exactly one backend, and an
// unknown name is refused with the registered ones listed.
#include <cstdio>
#include <stdexcept>
#include <string>

#include "ppfc/nlp/solver.hpp"

int main() {
  const auto names = ppfc::nlp::solver_names();
  if (names.size() != 1 || names[0] != "gpsqp") {
    std::fprintf(stderr, "expected exactly the gpsqp backend, got %zu\n", names.size());
    return 1;
  }
  try {
    (void)ppfc::nlp::make_solver("ipopt");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.find("known: gpsqp") == std::string::npos) {
      std::fprintf(stderr, "unexpected message: %s\n", e.what());
      return 1;
    }
    return ppfc::nlp::make_solver("gpsqp") ? 0 : 1;
  }
  std::fprintf(stderr, "make_solver(\"ipopt\") did not throw\n");
  return 1;
}
