// Loader (and writer) for the benchmark occupancy map format of worlds/maps/README.md:
// a YAML sequence of six single-key maps, in this order:
//   - start: [x, y(, z)]   - goal: [...]   - origin: [...]   (m; origin = min corner of cell 0)
//   - dim: [nx, ny(, nz)]  - resolution: r (m)   - data: [v0, v1, ...] (x fastest)
// Cell values: 100 -> kOccupied, -1 -> kUnknown (kept: callers choose the policy; the reference
// treats it as free), any other integer <= 0 -> kFree; anything else is an error.
// A small dedicated parser (planner/ has no yaml-cpp): flow sequences may span lines, `#`
// comments and blank lines are allowed, nothing else of YAML is.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

#include "planner/occupancy_grid.h"

namespace quadloop::planner {

// Bad map file. Message: "<file>: <key>: <value>: <what is allowed>" (or "<file>: line N: ..."
// for syntax errors).
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MapFile {
  OccupancyGrid grid;                              // dim() 2 or 3, kUnknown kept
  Eigen::Vector3d start{Eigen::Vector3d::Zero()};  // m, world; z = 0 for 2-D files
  Eigen::Vector3d goal{Eigen::Vector3d::Zero()};   // m, world; z = 0 for 2-D files
};

// Reads and parses a file. Throws MapError (also if it cannot be read).
MapFile LoadMapFile(const std::string& path);
// Parses file contents; `name` is used in error messages only.
MapFile ParseMapFile(const std::string& text, const std::string& name);
// Writes the same format (values 0, 100, -1; numbers with round-trip precision).
// Throws MapError if the file cannot be written or the grid is empty.
void SaveMapFile(const std::string& path, const MapFile& map);
std::string FormatMapFile(const MapFile& map);

}  // namespace quadloop::planner
