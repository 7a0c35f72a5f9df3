#include "sim/core/mujoco_ptr.h"

#include <mujoco/mujoco.h>

namespace quadloop::sim {

void ModelDeleter::operator()(mjModel* m) const { mj_deleteModel(m); }
void DataDeleter::operator()(mjData* d) const { mj_deleteData(d); }
void VfsDeleter::operator()(mjVFS* vfs) const {
  mj_deleteVFS(vfs);
  delete vfs;
}

VfsPtr MakeVfs() {
  VfsPtr vfs(new mjVFS());
  mj_defaultVFS(vfs.get());
  return vfs;
}

}  // namespace quadloop::sim
