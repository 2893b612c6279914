#include "dofbox/sim_robot/robot_dynamics.hpp"

#include <algorithm>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/module/module_load.hpp"

namespace dofbox {

namespace {

template <typename T>
void copy_n(const T* from, int n, T* to) {
  std::copy(from, from + n, to);
}

// What mj_forward reads of `from` (the state, the inputs and the solver's warm start),
// copied into `to`. mj_copyData would copy the whole arena as well (contacts and
// constraint rows for njmax / nconmax: megabytes per call, 3/4 of ex08's run time);
// mj_forward recomputes all of that from these fields, with the same result.
void copy_state(const mjModel& m, const mjData& from, mjData* to) {
  to->time = from.time;
  copy_n(from.qpos, m.nq, to->qpos);
  copy_n(from.qvel, m.nv, to->qvel);
  copy_n(from.act, m.na, to->act);
  copy_n(from.qacc_warmstart, m.nv, to->qacc_warmstart);
  copy_n(from.ctrl, m.nu, to->ctrl);
  copy_n(from.qfrc_applied, m.nv, to->qfrc_applied);
  copy_n(from.xfrc_applied, 6 * m.nbody, to->xfrc_applied);
  copy_n(from.mocap_pos, 3 * m.nmocap, to->mocap_pos);
  copy_n(from.mocap_quat, 4 * m.nmocap, to->mocap_quat);
  copy_n(from.userdata, m.nuserdata, to->userdata);
}

}  // namespace

void compute_forward(RobotWorld& world) { mj_forward(&world.model(), &world.data()); }

double gravity_hold_torque_Nm(const RobotWorld& world, std::size_t k, bool distal) {
  if (k >= world.joint_count()) {
    throw RangeError(fmt::format("gravity_hold_torque_Nm: module {} of {}", k, world.joint_count()));
  }
  const mjModel& m = world.model();
  const mjData& d = world.data();
  const std::string& name = world.robot().modules[k].name;
  const int j = mj_name2id(&m, mjOBJ_JOINT, name.c_str());
  const int jbody = m.jnt_bodyid[j];
  const Eigen::Vector3d anchor(d.xanchor[3 * j], d.xanchor[3 * j + 1], d.xanchor[3 * j + 2]);
  const Eigen::Vector3d axis(d.xaxis[3 * j], d.xaxis[3 * j + 1], d.xaxis[3 * j + 2]);
  const int payload = mj_name2id(&m, mjOBJ_BODY, "payload");
  double tau = 0.0;
  for (int b = 1; b < m.nbody; ++b) {
    if (b == payload) continue;
    bool below = false;  // b in the subtree of the joint's body
    for (int p = b; p > 0; p = m.body_parentid[p]) {
      if (p == jbody) {
        below = true;
        break;
      }
    }
    if (below != distal) continue;
    const Eigen::Vector3d r = Eigen::Vector3d(d.xipos[3 * b], d.xipos[3 * b + 1], d.xipos[3 * b + 2]) - anchor;
    const Eigen::Vector3d f(0.0, 0.0, -m.body_mass[b] * kGravity_m_s2);
    tau += axis.dot(r.cross(f));
  }
  return -tau;  // the joint supplies the opposite of gravity's torque
}

PlannedInverseDynamics::PlannedInverseDynamics(const RobotWorld& world)
    : free_model_(mj_copyModel(nullptr, &world.model())),
      actual_(mj_makeData(&world.model())),
      planned_(mj_makeData(&world.model())) {
  if (free_model_ == nullptr || actual_ == nullptr || planned_ == nullptr) {
    throw Error("PlannedInverseDynamics: MuJoCo could not allocate the model copy");
  }
  free_model_->opt.disableflags |= mjDSBL_CONSTRAINT;
  const mjModel& m = world.model();
  std::vector<bool> actuated(static_cast<std::size_t>(m.nv), false);
  for (std::size_t j = 0; j < world.joint_count(); ++j) {
    const int jid = mj_name2id(&m, mjOBJ_JOINT, world.robot().modules[j].name.c_str());
    joint_qpos_.push_back(m.jnt_qposadr[jid]);
    joint_dofs_.push_back(m.jnt_dofadr[jid]);
    actuated[static_cast<std::size_t>(m.jnt_dofadr[jid])] = true;
  }
  for (int i = 0; i < m.nv; ++i) {
    if (!actuated[static_cast<std::size_t>(i)]) unactuated_dofs_.push_back(i);
  }
  mass_matrix_.resize(static_cast<std::size_t>(m.nv) * static_cast<std::size_t>(m.nv));
  contact_force_.resize(static_cast<std::size_t>(m.nv));
}

PlannedInverseDynamics::~PlannedInverseDynamics() {
  mj_deleteData(planned_);
  mj_deleteData(actual_);
  mj_deleteModel(free_model_);
}

std::vector<double> PlannedInverseDynamics::torques_Nm(const RobotWorld& world, std::span<const double> q,
                                                       std::span<const double> qd, std::span<const double> qdd) {
  const std::size_t n = joint_dofs_.size();
  if (q.size() != n || qd.size() != n || qdd.size() != n) {
    throw RangeError(fmt::format("PlannedInverseDynamics: {} / {} / {} planned values for {} joints", q.size(),
                                 qd.size(), qdd.size(), n));
  }
  const mjModel& m = world.model();
  const int nv = m.nv;
  // The simulated state as it stands: its contacts and their forces.
  copy_state(m, world.data(), actual_);
  mj_forward(&m, actual_);

  // The planned pose: the base (and payload) as simulated, the joints as planned.
  copy_state(m, world.data(), planned_);
  for (std::size_t j = 0; j < n; ++j) {
    planned_->qpos[joint_qpos_[j]] = q[j];
    planned_->qvel[joint_dofs_[j]] = qd[j];
  }
  for (int i = 0; i < nv; ++i) planned_->qacc[i] = 0.0;
  for (std::size_t j = 0; j < n; ++j) planned_->qacc[joint_dofs_[j]] = qdd[j];
  // Constraints disabled: qfrc_inverse = M qacc + bias - passive, the kinematics of
  // the planned pose computed on the way (used by mj_applyFT below).
  mj_inverse(free_model_, planned_);
  mj_fullM(free_model_, mass_matrix_.data(), planned_->qM);

  // Contact forces of the simulated state, carried with their bodies into the planned
  // pose. mj_contactForce gives the force on geom2 in the contact frame (rows of
  // `frame` are the frame's axes in world coordinates); geom1 gets the opposite.
  std::fill(contact_force_.begin(), contact_force_.end(), 0.0);
  for (int c = 0; c < actual_->ncon; ++c) {
    const mjContact& con = actual_->contact[c];
    mjtNum local[6];
    mj_contactForce(&m, actual_, c, local);
    mjtNum force[3] = {0, 0, 0};
    mjtNum torque[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) {
        force[k] += con.frame[3 * i + k] * local[i];
        torque[k] += con.frame[3 * i + k] * local[3 + i];
      }
    }
    for (int side = 0; side < 2; ++side) {
      const int body = m.geom_bodyid[side == 0 ? con.geom1 : con.geom2];
      if (body == 0) continue;  // the world (floor) has no degrees of freedom
      const double sign = side == 0 ? -1.0 : 1.0;
      // The contact point in the body's frame (simulated pose), then in the planned pose.
      mjtNum rel[3], point_local[3], point[3];
      mju_sub3(rel, con.pos, actual_->xpos + 3 * body);
      mju_mulMatTVec(point_local, actual_->xmat + 9 * body, rel, 3, 3);
      mju_mulMatVec(point, planned_->xmat + 9 * body, point_local, 3, 3);
      mju_addTo3(point, planned_->xpos + 3 * body);
      mjtNum f[3], t[3];
      mju_scl3(f, force, sign);
      mju_scl3(t, torque, sign);
      mj_applyFT(&m, planned_, f, t, point, body, contact_force_.data());
    }
  }

  // Residual with the unactuated accelerations still zero, then solve for them.
  std::vector<double> r(static_cast<std::size_t>(nv));
  for (int i = 0; i < nv; ++i) r[i] = planned_->qfrc_inverse[i] - contact_force_[i];
  const auto nu = static_cast<Eigen::Index>(unactuated_dofs_.size());
  Eigen::MatrixXd Muu(nu, nu);
  Eigen::VectorXd ru(nu);
  for (Eigen::Index a = 0; a < nu; ++a) {
    ru(a) = r[unactuated_dofs_[a]];
    for (Eigen::Index b = 0; b < nu; ++b) Muu(a, b) = mass_matrix_[unactuated_dofs_[a] * nv + unactuated_dofs_[b]];
  }
  const Eigen::VectorXd au = nu > 0 ? Eigen::VectorXd(Muu.ldlt().solve(-ru)) : Eigen::VectorXd();
  std::vector<double> tau(n);
  for (std::size_t j = 0; j < n; ++j) {
    const int dj = joint_dofs_[j];
    double t = r[dj];
    for (Eigen::Index a = 0; a < nu; ++a) t += mass_matrix_[dj * nv + unactuated_dofs_[a]] * au(a);
    tau[j] = t;
  }
  return tau;
}

}  // namespace dofbox
