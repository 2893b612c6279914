#include "dofbox/sim_robot/robot_floor_rest.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <mujoco/mujoco.h>

#include "dofbox/sim_robot/robot_world.hpp"

namespace dofbox {

double rest_on_floor(RobotWorld& world) {
  const mjModel* m = &world.model();
  mjData* d = &world.data();
  const int root_joint = mj_name2id(m, mjOBJ_JOINT, "root");
  if (root_joint < 0 || m->jnt_type[root_joint] != mjJNT_FREE) return 0.0;
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  const double floor_z = floor >= 0 ? d->geom_xpos[3 * floor + 2] : 0.0;
  const int robot_root = m->body_rootid[m->jnt_bodyid[root_joint]];
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    if (body == 0 || m->body_rootid[body] != robot_root) continue;  // the floor, a payload
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;  // drawn only
    const double* p = d->geom_xpos + 3 * g;
    const double* r = d->geom_xmat + 9 * g;  // row-major: world = R * local
    if (m->geom_type[g] == mjGEOM_BOX) {
      const double* h = m->geom_size + 3 * g;
      for (int corner = 0; corner < 8; ++corner) {
        const double l[3] = {(corner & 1) != 0 ? h[0] : -h[0], (corner & 2) != 0 ? h[1] : -h[1],
                             (corner & 4) != 0 ? h[2] : -h[2]};
        lowest = std::min(lowest, p[2] + r[6] * l[0] + r[7] * l[1] + r[8] * l[2]);
      }
    } else {
      lowest = std::min(lowest, p[2] - m->geom_rbound[g]);
    }
  }
  if (!std::isfinite(lowest)) return 0.0;
  const double dz = floor_z - lowest;
  d->qpos[m->jnt_qposadr[root_joint] + 2] += dz;
  mj_forward(m, d);
  return dz;
}

}  // namespace dofbox
