// The evaluation functions allocate nothing once the ChainData exists: malloc is counted
// around the calls (this executable's allocator, ppfc/testing/allocation_counter.hpp).
#include <gtest/gtest.h>

#include <random>

#include "kinematics_test_util.hpp"
#include "ppfc/kinematics/kinematics.hpp"
#include "ppfc/testing/allocation_counter.hpp"

namespace ppfc::kinematics {
namespace {

TEST(kinematicsNoAlloc, EvaluationDoesNotAllocate) {
  if (!ppfc::testing::kMallocCounted)
    GTEST_SKIP() << "malloc counting needs glibc or AddressSanitizer";
  for (const Chain& chain : {test::panda_with_tool(), test::kitchen_sink_chain()}) {
    ChainData data(chain);
    std::mt19937 rng(3);
    const Eigen::VectorXd q = test::random_q(chain, rng);
    const Eigen::VectorXd qd = test::random_vector(chain.num_joints(), 1.0, rng);
    const Eigen::Map<const Eigen::VectorXd> q_map(q.data(), q.size());
    const auto count = ppfc::testing::count_allocations([&] {
      for (int k = 0; k < 10; ++k) {
        compute_pose(chain, data, q);
        compute_jacobian(chain, data, q);
        compute_second_order(chain, data, q, qd);
        compute_jacobian(chain, data, q_map);
        compute_jacobian(chain, data, q.segment(0, q.size()));
      }
    });
    EXPECT_EQ(count.malloc, 0) << chain.robot_name();
  }
  // The counter works.
  EXPECT_GT(
      ppfc::testing::count_allocations([] { ChainData data(test::panda_with_tool()); }).malloc, 0);
}

}  // namespace
}  // namespace ppfc::kinematics
