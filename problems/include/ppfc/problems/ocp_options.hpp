#pragma once
// Options of the PPFC optimal control problem (method.md sections 2-5) with their
// defaults. Table I of the letter is unreadable in the OCR, so the defaults are ppfc's
// own, tuned on the embedded bio-printing scenario; docs/ocp.md justifies each.
#include <string>

#include "ppfc/problems/path.hpp"

namespace ppfc::problems {

enum class Formulation {
  kCondensed,  // the letter's: inputs mu = [u_1; ..; u_hp] only (eq. 2)
  kSparse,     // multiple shooting: states and inputs, the model as linear equalities
};
const char* to_string(Formulation f);
Formulation formulation_from_string(const std::string& name);  // "condensed" | "sparse"

// Which form of the axis term and of the joint-velocity regularisation the default cost
// (default_cost_terms) uses; the names are the cost terms' (docs/ocp.md compares them).
enum class AxisTerm {
  kAlignment,  // the letter's "axis_alignment": 1 - n . n_d, quartic in the angle
  kCross,      // "axis_cross": n x n_d, quadratic in the angle
};
enum class VelocityTerm {
  kJointVelocity,  // the letter's "joint_velocity": q', which opposes the progress
  kDeviation,      // "joint_velocity_deviation": q' - q'_d, q'_d realises v_d
};
const char* to_string(AxisTerm t);                        // the term names
AxisTerm axis_term_from_string(const std::string& name);  // throws listing the known
const char* to_string(VelocityTerm t);
VelocityTerm velocity_term_from_string(const std::string& name);

struct OcpWeights {
  double lateral_error = 2.0e7;     // k_d   [1/m^2]       eq. 12
  double axis_alignment = 2.0e7;    // k_a   [-]           eq. 12
  double tangential_speed = 2.0e3;  // k_v   [s^2/m^2]     eq. 13
  double input = 1.0e-3;            // k_u   [s^4/rad^2]   eq. 4
  double input_rate = 1.0e-3;       // k_du  [s^4/rad^2]   eq. 4
  double joint_velocity = 1.0e-1;   // k_q   [s^2/rad^2]   eq. 4
  // ppfc's forms (docs/ocp.md): k_n for |n x n_d|^2 and k_qd for |q' - q'_d|^2.
  double axis_cross = 1.0e3;                 // k_n   [-]
  double joint_velocity_deviation = 1.0e-1;  // k_qd  [s^2/rad^2]
};

struct OcpOptions {
  int hp = 8;          // prediction horizon (steps)
  double dt = 0.01;    // control period [s]
  double v_d = 0.005;  // desired tangential speed [m/s]
  OcpWeights weights;
  Formulation formulation = Formulation::kCondensed;
  // Simple bounds |u_i| <= q''_max from the chain's acceleration limits (method.md
  // section 4, a ppfc choice).
  bool acceleration_bounds = true;
  // Algorithm 2: stop when |mu_new - mu|_inf < outer_tolerance, when the segment indices
  // no longer change, or after max_outer_iterations.
  double outer_tolerance = 1e-6;
  int max_outer_iterations = 5;
  // n_d outside the frozen segment: blended (default; extrapolated, and continuous
  // across segment switches), extrapolated (smooth within a segment, which the
  // gradient-based inner solve needs, but it jumps at a switch with the tool off the
  // path) or clamped as eq. 7 is written (a kink at the segment ends that stalls line
  // searches). docs/ocp.md discusses the choice.
  AxisInterpolation axis_interpolation = AxisInterpolation::kBlended;
  // The forms of the axis and joint-velocity terms of default_cost_terms(): ppfc's by
  // default (no speed deficit, no axis bias; docs/ocp.md), the letter's by name.
  AxisTerm axis_term = AxisTerm::kCross;
  VelocityTerm velocity_term = VelocityTerm::kDeviation;
  // Margin kept inside the joint position and velocity limits (fraction of the range /
  // of the limit), so that the integration between controller periods cannot cross them.
  double limit_margin = 0.0;
  // Viability (docs/ocp.md "Limits that bind"): a terminal braking row per joint, so
  // that from every predicted state the joint can still stop inside its range at its
  // acceleration limit (needs acceleration_bounds and finite limits). Off here, on in
  // every scenario (sim/scenario.cpp): with it, Ipopt at tolerance 1e-10 needs far more
  // iterations on the unit tests' random states (docs/ocp.md "Limits that bind").
  bool braking_constraint = false;
  // > 0: exact-penalty (L1) slacks on the position and braking rows with this weight
  // [1/rad] (velocity and acceleration stay hard), so that a measured state outside the
  // feasible set still gives a plan that steers back; 0: hard position limits.
  double position_slack_penalty = 0.0;
  // Refuse (std::invalid_argument, before allocating) a formulation whose NLP structure
  // is estimated above this many MiB (estimate_formulation_bytes, ocp.hpp): the condensed
  // form at hp = 1000 would need hundreds of GiB and end in std::bad_alloc.
  double memory_limit_mib = 2048.0;

  // Throws std::invalid_argument naming the first bad value.
  void validate() const;
};

}  // namespace ppfc::problems
