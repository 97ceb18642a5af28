#pragma once
// Umbrella header of ppfc::kinematics.
#include "ppfc/kinematics/chain.hpp"
#include "ppfc/kinematics/error.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/kinematics/panda.hpp"
