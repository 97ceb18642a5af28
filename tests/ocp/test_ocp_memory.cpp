// The formulation's memory estimate and the clear refusal of a formulation that would not
// fit (instead of std::bad_alloc): the condensed form at hp = 1000, a lowered limit, and
// the growth of the estimate with hp (cubic condensed, linear sparse).
#include <gtest/gtest.h>

#include <iostream>
#include <stdexcept>
#include <string>

#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

namespace problems = ppfc::problems;

namespace {

problems::OcpOptions options(int hp, problems::Formulation f) {
  problems::OcpOptions o;
  o.hp = hp;
  o.formulation = f;
  return o;
}

double megabytes(const problems::OcpOptions& o) {
  return problems::estimate_formulation_bytes(o, 7, problems::default_cost_terms(o)) / 1e6;
}

}  // namespace

TEST(OcpMemory, CondensedHp1000IsRefusedByNameBeforeAllocating) {
  const auto o = options(1000, problems::Formulation::kCondensed);
  try {
    problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("condensed formulation at hp = 1000"), std::string::npos) << m;
    EXPECT_NE(m.find("GiB"), std::string::npos) << m;
    EXPECT_NE(m.find("memory_limit_mib = 2048"), std::string::npos) << m;
    EXPECT_NE(m.find("ocp.formulation = \"sparse\""), std::string::npos) << m;
  }
}

TEST(OcpMemory, SparseHp1000FitsAndEvaluates) {
  const auto o = options(1000, problems::Formulation::kSparse);
  EXPECT_LT(megabytes(o), 500.0);
  problems::PpfcOcp ocp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o);
  EXPECT_EQ(ocp.horizon(), 1000);
  EXPECT_EQ(ocp.problem().num_variables(), 3 * 7 * 1000);
}

TEST(OcpMemory, TheLimitIsAnOption) {
  auto o = options(8, problems::Formulation::kCondensed);
  o.memory_limit_mib = 1e-3;  // 1 KiB: even hp 8 is refused
  EXPECT_THROW(
      problems::PpfcOcp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o),
      std::invalid_argument);
  o.memory_limit_mib = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.memory_limit_mib = 2048.0;
  EXPECT_NO_THROW(
      problems::PpfcOcp(ppfc::testing::printing_panda(), ppfc::testing::cylinder_raster(), o));
}

// Peak resident sizes of `ppfc ocp eval` (bio-printing problem, condensed; measured with
// /usr/bin/time -v, docs/ocp-eval.md): hp 25: 23.5 MB, hp 50: 115 MB, hp 100: 713 MB. The
// estimate is of the structure alone, so it must stay within a small factor of these.
TEST(OcpMemory, EstimateFollowsTheMeasuredGrowth) {
  const double e25 = megabytes(options(25, problems::Formulation::kCondensed));
  const double e50 = megabytes(options(50, problems::Formulation::kCondensed));
  const double e100 = megabytes(options(100, problems::Formulation::kCondensed));
  std::cout << "estimated condensed: hp 25 " << e25 << " MB, hp 50 " << e50 << " MB, hp 100 "
            << e100 << " MB\n";
  EXPECT_GT(e50, 0.3 * 115.0);
  EXPECT_LT(e50, 3.0 * 115.0);
  EXPECT_GT(e100, 0.3 * 713.0);
  EXPECT_LT(e100, 3.0 * 713.0);
  // Cubic in hp for the condensed form, linear for the sparse one.
  const double c = megabytes(options(200, problems::Formulation::kCondensed)) /
                   megabytes(options(100, problems::Formulation::kCondensed));
  EXPECT_GT(c, 6.0);
  EXPECT_LT(c, 8.5);
  const double s = megabytes(options(200, problems::Formulation::kSparse)) /
                   megabytes(options(100, problems::Formulation::kSparse));
  EXPECT_GT(s, 1.8);
  EXPECT_LT(s, 2.2);
}
