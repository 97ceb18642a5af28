#pragma once
// The Python Chain: a kinematics::Chain and a workspace for its evaluations.
#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/evaluate.hpp"

namespace ppfc::python {

struct ChainHandle {
  explicit ChainHandle(kinematics::Chain c) : chain(std::move(c)), data(chain) {}
  ChainHandle(const ChainHandle& other) : chain(other.chain), data(chain) {}
  ChainHandle& operator=(const ChainHandle&) = delete;
  kinematics::Chain chain;
  kinematics::ChainData data;
};

}  // namespace ppfc::python
