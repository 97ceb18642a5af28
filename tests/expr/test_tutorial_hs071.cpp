// The tutorial of docs/modelling.md, compiled and run: HS071 in a handful of lines.
// Keep the block between the markers identical to the one in the document (the test
// below checks that it is).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "ppfc/nlp/opti.hpp"

namespace {

ppfc::nlp::SolveResult tutorial(const char* solver) {
  // --- tutorial begin
  using namespace ppfc::nlp;
  Opti opti;
  ExprVector x = opti.variable("x", 4, 1.0, 5.0, Vector{{1.0, 5.0, 5.0, 1.0}});
  opti.minimize(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]);
  opti.subject_to(x[0] * x[1] * x[2] * x[3] >= 25);
  opti.subject_to(sumsqr(x) == 40);
  SolveResult result = opti.solve(solver);  // "ipopt" or "gpsqp"
  // --- tutorial end
  return result;
}

std::string block(const std::string& text) {
  const auto begin = text.find("// --- tutorial begin");
  const auto end = text.find("// --- tutorial end");
  if (begin == std::string::npos || end == std::string::npos) return {};
  std::string inner = text.substr(begin, end - begin);
  // Compare without indentation.
  std::string out;
  std::istringstream lines(inner);
  for (std::string line; std::getline(lines, line);) {
    const std::string trimmed = line.substr(std::min(line.find_first_not_of(' '), line.size()));
    if (!trimmed.empty()) out += trimmed + "\n";
  }
  return out;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(ModellingTutorial, Hs071InAHandfulOfLines) {
  for (const char* solver : {"ipopt", "gpsqp"}) {
    const ppfc::nlp::SolveResult r = tutorial(solver);
    ASSERT_TRUE(ppfc::nlp::succeeded(r.status)) << solver << ": " << r.message;
    EXPECT_NEAR(r.objective, 17.0140172891, 1e-7) << solver;
    EXPECT_NEAR(r.x[1], 4.7429996418, 1e-6) << solver;
  }
}

TEST(ModellingTutorial, TheDocumentShowsThisCode) {
  const std::string doc = block(read(std::string(PPFC_SOURCE_DIR) + "/docs/modelling.md"));
  const std::string code =
      block(read(std::string(PPFC_SOURCE_DIR) + "/tests/expr/test_tutorial_hs071.cpp"));
  ASSERT_FALSE(code.empty());
  EXPECT_EQ(doc, code)
      << "docs/modelling.md's tutorial differs from tests/expr/test_tutorial_hs071.cpp";
}
