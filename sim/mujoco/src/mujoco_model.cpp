#include "ppfc/sim/mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "ppfc/sim/mujoco_surface.hpp"

namespace ppfc::sim {

namespace {

// Full precision, so that MuJoCo's kinematics equal ppfc's to rounding (1e-9).
std::string numbers(std::initializer_list<double> values) {
  std::ostringstream os;
  os.precision(17);
  bool first = true;
  for (double v : values) {
    os << (first ? "" : " ") << v;
    first = false;
  }
  return os.str();
}

std::string pose(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond r(t.linear());
  const Eigen::Vector3d p = t.translation();
  return "pos=\"" + numbers({p.x(), p.y(), p.z()}) + "\" quat=\"" +
         numbers({r.w(), r.x(), r.y(), r.z()}) + "\"";
}

// <inertial>: MuJoCo refuses a moving body without mass and inertia (mjMINVAL), and an
// inertia that is not positive definite; say which link instead.
std::string inertial(const kinematics::Joint& j) {
  if (!j.has_inertial) {
    throw std::invalid_argument("link '" + j.link + "' (moved by joint '" + j.name +
                                "') has no <inertial>: the MuJoCo plant needs the mass and "
                                "inertia of every moving link");
  }
  const kinematics::Inertial& in = j.inertial;
  const Eigen::Matrix3d& i = in.inertia;
  if (!(in.mass > 0.0) ||
      !(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(i).eigenvalues().minCoeff() > 0.0)) {
    throw std::invalid_argument("link '" + j.link + "' (moved by joint '" + j.name +
                                "') has a mass or inertia that is not positive");
  }
  return "<inertial pos=\"" + numbers({in.com.x(), in.com.y(), in.com.z()}) + "\" mass=\"" +
         numbers({in.mass}) + "\" fullinertia=\"" +
         numbers({i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)}) + "\"/>";
}

// A small solid sphere of mass m at p (the tool, the payload).
std::string point_mass(const char* name, double m, const Eigen::Vector3d& p) {
  const double r = 0.02;  // [m] radius of gyration: a compact body
  const double i = 0.4 * m * r * r;
  return std::string("<body name=\"") + name + "\" pos=\"" + numbers({p.x(), p.y(), p.z()}) +
         "\"><inertial pos=\"0 0 0\" mass=\"" + numbers({m}) + "\" diaginertia=\"" +
         numbers({i, i, i}) + "\"/></body>";
}

}  // namespace

std::string mjcf_from_chain(const kinematics::Chain& chain, const MujocoModelOptions& options) {
  std::ostringstream x;
  // The tool's parameters win the contact (priority); solref is set after compiling
  // (MujocoModel::set_tool_contact: it needs the compiled inverse masses).
  const ToolContactOptions& tc = options.tool_contact;
  const double d = tc.impedance;
  const std::string contact = "condim=\"1\" solimp=\"" + numbers({d, d, 0.001, 0.5, 2.0}) + "\"";
  MujocoSurfaceXml surface;
  if (options.surface != nullptr) (void)mjcf_surface(*options.surface, contact, surface);
  x << "<mujoco model=\"ppfc_" << chain.robot_name() << "\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option timestep=\"" << numbers({options.timestep}) << "\" gravity=\"0 0 -9.81\"/>\n";
  if (!surface.assets.empty()) x << "<asset>\n" << surface.assets << "</asset>\n";
  x << "<worldbody>\n" << surface.geoms;
  const auto& joints = chain.joints();
  for (const kinematics::Joint& j : joints) {
    x << "<body name=\"" << j.link << "\" " << pose(j.origin) << ">\n"
      << "<joint name=\"" << j.name << "\" type=\""
      << (j.type == kinematics::JointType::kPrismatic ? "slide" : "hinge") << "\" axis=\""
      << numbers({j.axis.x(), j.axis.y(), j.axis.z()}) << "\"";
    if (std::isfinite(j.lower) && std::isfinite(j.upper)) {
      x << " limited=\"true\" range=\"" << numbers({j.lower, j.upper}) << "\"";
    }
    x << "/>\n" << inertial(j) << "\n";
  }
  // The tool: its frame at the TCP, its mass half-way between the flange and the TCP.
  const Eigen::Isometry3d flange_to_tcp = chain.tip_offset() * chain.tool();
  x << "<body name=\"tool\" " << pose(flange_to_tcp) << "><site name=\"tcp\"/>";
  if (tc.radius > 0.0) {
    x << "<geom name=\"tool\" type=\"sphere\" size=\"" << numbers({tc.radius}) << "\" pos=\"0 0 "
      << numbers({-tc.radius}) << "\" priority=\"1\" " << contact << "/>";
  }
  if (options.payload_mass > 0.0) {
    x << point_mass("payload", options.payload_mass, Eigen::Vector3d::Zero());
  }
  x << "</body>\n";
  if (options.tool_mass > 0.0) {
    x << point_mass("tool_mass", options.tool_mass,
                    0.5 * (chain.tip_offset().translation() + flange_to_tcp.translation()));
  }
  for (std::size_t k = 0; k < joints.size(); ++k) x << "</body>\n";
  x << "</worldbody>\n</mujoco>\n";
  return x.str();
}

MujocoModel::MujocoModel(const kinematics::Chain& chain, const MujocoModelOptions& options) {
  const std::string text = mjcf_from_chain(chain, options);
  // The model from memory: a virtual file (mjVFS is ~2 MB: on the heap).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "ppfc_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(text.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot make the virtual model file");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], text.data(), text.size());
  std::array<char, 1000> error{};
  model_ = mj_loadXML(name, vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  if (!model_) throw std::runtime_error(std::string("MuJoCo refused the model: ") + error.data());
  data_ = mj_makeData(model_);
  tcp_site_ = mj_name2id(model_, mjOBJ_SITE, "tcp");
  tool_geom_ = mj_name2id(model_, mjOBJ_GEOM, "tool");
  has_surface_ = mj_name2id(model_, mjOBJ_GEOM, "surface_0") >= 0;
  if (tool_geom_ >= 0) set_tool_contact(options.tool_contact);
}

void MujocoModel::set_tool_contact(const ToolContactOptions& c) {
  const double a = model_->body_invweight0[2 * model_->geom_bodyid[tool_geom_]];
  const double scale = a * (1.0 - c.impedance);
  model_->geom_solref[mjNREF * tool_geom_] = -c.stiffness * scale;
  model_->geom_solref[mjNREF * tool_geom_ + 1] =
      -2.0 * c.damping_ratio * std::sqrt(c.stiffness / a) * scale;
}

MujocoModel::~MujocoModel() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

}  // namespace ppfc::sim
