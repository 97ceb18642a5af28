// The evaluation functions allocate nothing once the ChainData exists. malloc is
// interposed by this executable (glibc only; not under AddressSanitizer, which owns
// malloc itself) and counted around the calls.
#include <gtest/gtest.h>

#include <cstddef>
#include <random>

#include "kinematics_test_util.hpp"
#include "ppfc/kinematics/kinematics.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define PPFC_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PPFC_COUNT_MALLOC 0
#endif
#endif
#if !defined(PPFC_COUNT_MALLOC) && defined(__GLIBC__)
#define PPFC_COUNT_MALLOC 1
#endif
#if !defined(PPFC_COUNT_MALLOC)
#define PPFC_COUNT_MALLOC 0
#endif

#if PPFC_COUNT_MALLOC
namespace {
std::size_t g_malloc_calls = 0;
}
extern "C" void* __libc_malloc(std::size_t size) noexcept;  // NOLINT(bugprone-reserved-identifier)
extern "C" void* malloc(std::size_t size) noexcept {
  ++g_malloc_calls;
  return __libc_malloc(size);
}
#endif

namespace ppfc::kinematics {
namespace {

TEST(kinematicsNoAlloc, EvaluationDoesNotAllocate) {
#if !PPFC_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting needs glibc and no AddressSanitizer";
#else
  for (const Chain& chain : {test::panda_with_tool(), test::kitchen_sink_chain()}) {
    ChainData data(chain);
    std::mt19937 rng(3);
    const Eigen::VectorXd q = test::random_q(chain, rng);
    const Eigen::VectorXd qd = test::random_vector(chain.num_joints(), 1.0, rng);
    const Eigen::Map<const Eigen::VectorXd> q_map(q.data(), q.size());
    const std::size_t before = g_malloc_calls;
    for (int k = 0; k < 10; ++k) {
      compute_pose(chain, data, q);
      compute_jacobian(chain, data, q);
      compute_second_order(chain, data, q, qd);
      compute_jacobian(chain, data, q_map);
      compute_jacobian(chain, data, q.segment(0, q.size()));
    }
    const std::size_t calls = g_malloc_calls - before;
    EXPECT_EQ(calls, 0u) << chain.robot_name();
  }
  // The counter works.
  const std::size_t before = g_malloc_calls;
  ChainData data(test::panda_with_tool());
  EXPECT_GT(g_malloc_calls, before);
#endif
}

}  // namespace
}  // namespace ppfc::kinematics
