// ppfc.Chain: a kinematics::Chain with its own ChainData workspace, so fk / jacobian
// from Python allocate only their numpy results.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "chain_handle.hpp"
#include "ppfc/kinematics/error.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/kinematics/panda.hpp"

namespace ppfc::python {

using kinematics::Chain;
using kinematics::KinematicsError;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// q as a view of the numpy array (no copy), after checking its size.
Eigen::Map<const Eigen::VectorXd> joints(const ChainHandle& c, const Array& q, const char* what) {
  if (q.ndim() != 1 || q.shape(0) != c.chain.num_joints()) {
    throw KinematicsError(std::string(what) + ": expected " + std::to_string(c.chain.num_joints()) +
                          " joint values, got " + std::to_string(q.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(q.data(), q.shape(0));
}

// A tool given as a 4x4 homogeneous matrix or as (x, y, z, roll, pitch, yaw).
void apply_tool(Chain& chain, const py::object& tool) {
  if (tool.is_none()) return;
  const auto a = py::cast<Eigen::MatrixXd>(
      py::module_::import("numpy").attr("asarray")(tool, py::arg("dtype") = "float64"));
  if (a.rows() == 4 && a.cols() == 4) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.matrix() = a;
    chain.set_tool(t);
  } else if (a.size() == 6) {
    chain.set_tool(a(0), a(1), a(2), a(3), a(4), a(5));
  } else {
    throw KinematicsError("tool: expected a 4x4 matrix or (x, y, z, roll, pitch, yaw), got " +
                          std::to_string(a.rows()) + "x" + std::to_string(a.cols()) + " values");
  }
}

}  // namespace

void bind_kinematics(py::module_& m) {
  py::class_<ChainHandle>(m, "Chain",
                          "A serial kinematic chain (base link -> tip link of a URDF) with a "
                          "tool frame after the tip. Positions in the base frame [m].")
      .def_static(
          "from_urdf",
          [](const std::filesystem::path& path, const std::string& base, const std::string& tip,
             const py::object& tool) {
            ChainHandle c(Chain::from_urdf_file(path, base, tip));
            apply_tool(c.chain, tool);
            return c;
          },
          py::arg("path"), py::arg("base"), py::arg("tip"), py::arg("tool") = py::none(),
          "Reads the chain base -> tip of a URDF file. tool: 4x4 matrix or (x, y, z, roll, "
          "pitch, yaw) of the tool frame in the tip frame (default: identity).")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const std::string& base, const std::string& tip,
             const py::object& tool) {
            ChainHandle c(Chain::from_urdf_string(xml, base, tip));
            apply_tool(c.chain, tool);
            return c;
          },
          py::arg("xml"), py::arg("base"), py::arg("tip"), py::arg("tool") = py::none(),
          "As from_urdf, from the URDF text.")
      .def(
          "fk",
          [](ChainHandle& c, const Array& q) {
            kinematics::compute_pose(c.chain, c.data, joints(c, q, "fk(q)"));
            // numpy arrays filled in place: the Eigen return casters' heap copies and
            // capsules would double the call's cost (python/bench/overhead.py).
            py::array_t<double> p(3);
            Eigen::Map<Eigen::Vector3d>(p.mutable_data()) = c.data.position;
            py::array_t<double> r({3, 3});
            Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(r.mutable_data()) =
                c.data.rotation;
            return py::make_tuple(std::move(p), std::move(r));
          },
          py::arg("q"),
          "Forward kinematics: (position (3,), rotation (3, 3)) of the tool frame in the base "
          "frame; the tool axis n is rotation[:, 2].")
      .def(
          "jacobian",
          [](ChainHandle& c, const Array& q) {
            kinematics::compute_jacobian(c.chain, c.data, joints(c, q, "jacobian(q)"));
            const Eigen::Index n = c.chain.num_joints();
            py::array_t<double> j({Eigen::Index{6}, n});
            Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(
                j.mutable_data(), 6, n) = c.data.jacobian;
            return j;
          },
          py::arg("q"),
          "Geometric Jacobian (6, n) at the tool point, rows [J_p; J_w] in the base frame.")
      .def(
          "set_tool", [](ChainHandle& c, const py::object& tool) { apply_tool(c.chain, tool); },
          py::arg("tool"), "Replaces the tool frame (4x4 or (x, y, z, roll, pitch, yaw)).")
      .def_property_readonly(
          "tool", [](const ChainHandle& c) { return Eigen::Matrix4d(c.chain.tool().matrix()); })
      .def_property_readonly("num_joints",
                             [](const ChainHandle& c) { return c.chain.num_joints(); })
      .def_property_readonly("joint_names",
                             [](const ChainHandle& c) { return c.chain.joint_names(); })
      .def_property_readonly("robot_name",
                             [](const ChainHandle& c) { return c.chain.robot_name(); })
      .def_property_readonly("base_link", [](const ChainHandle& c) { return c.chain.base_link(); })
      .def_property_readonly("tip_link", [](const ChainHandle& c) { return c.chain.tip_link(); })
      .def_property_readonly(
          "position_lower", [](const ChainHandle& c) { return c.chain.position_lower(); },
          "Lower position limits [rad or m] (-inf for continuous joints).")
      .def_property_readonly("position_upper",
                             [](const ChainHandle& c) { return c.chain.position_upper(); })
      .def_property_readonly("velocity_limits",
                             [](const ChainHandle& c) { return c.chain.velocity_limits(); })
      .def_property_readonly(
          "acceleration_limits", [](const ChainHandle& c) { return c.chain.acceleration_limits(); },
          "Acceleration limits (URDF extensions or set; +inf where none).")
      .def_property_readonly("jerk_limits",
                             [](const ChainHandle& c) { return c.chain.jerk_limits(); })
      .def("__repr__", [](const ChainHandle& c) {
        return "<ppfc.Chain " + c.chain.robot_name() + ": " + c.chain.base_link() + " -> " +
               c.chain.tip_link() + ", " + std::to_string(c.chain.num_joints()) + " joints>";
      });
  m.def(
      "embedded_panda",
      [](const py::object& tool) {
        ChainHandle c(kinematics::panda_chain());
        apply_tool(c.chain, tool);
        return c;
      },
      py::arg("tool") = py::none(),
      "The embedded Franka Emika Panda, panda_link0 -> panda_link8 (flange), with the "
      "published acceleration limits; tool as in Chain.from_urdf.");
  m.def(
      "panda_urdf", [] { return std::string(kinematics::panda_urdf()); },
      "The text of the embedded robots/panda.urdf.");
}

}  // namespace ppfc::python
