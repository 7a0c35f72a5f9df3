#pragma once
// Owners of the MuJoCo objects sim/ makes: every mjModel, mjData and mjVFS is held by one of these
// from the moment it exists, so a throw on any path (a bad world, a missing vehicle part) frees
// it. The header needs no MuJoCo include: the deleters are defined in mujoco_ptr.cc.
#include <memory>

struct mjModel_;
struct mjData_;
struct mjVFS_;

namespace quadloop::sim {

struct ModelDeleter {
  void operator()(mjModel_* m) const;  // mj_deleteModel
};
struct DataDeleter {
  void operator()(mjData_* d) const;  // mj_deleteData
};
struct VfsDeleter {
  void operator()(mjVFS_* vfs) const;  // mj_deleteVFS, then frees the struct
};

using ModelPtr = std::unique_ptr<mjModel_, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData_, DataDeleter>;
using VfsPtr = std::unique_ptr<mjVFS_, VfsDeleter>;

/// An empty mjVFS (mj_defaultVFS) on the heap: the struct is about 2 MB in MuJoCo 2.2.2.
VfsPtr MakeVfs();

}  // namespace quadloop::sim
