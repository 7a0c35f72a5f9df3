#include "planner/planning_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <stdexcept>
#include <string>

#include "config/check.h"
#include "planner/distance_field.h"

namespace quadloop::planner {

namespace {

// v[i] = sqrt(v[i]) * res for i < n (squared cell distances to metres). Two at a time in SSE2
// (sqrtpd rounds as sqrtsd does, correctly; std::sqrt does not vectorise, for errno).
void SqrtTimes(double* v, std::size_t n, double res) {
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128d r = _mm_set1_pd(res);
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(v + i, _mm_mul_pd(_mm_sqrt_pd(_mm_loadu_pd(v + i)), r));
#endif
  for (; i < n; ++i) v[i] = std::sqrt(v[i]) * res;
}

}  // namespace

bool PlanningMap::IsFree(const Eigen::Vector3d& p_W) const {
  return inflated.At(inflated.CellOf(p_W)) == kFree;
}

double PlanningMap::Clearance(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3i c = raw.CellOf(p_W);
  if (!raw.InBounds(c)) return 0.0;
  return raw_distance_m[static_cast<std::size_t>(raw.Index(c))];
}

double PlanningMap::InflatedDistance(const Eigen::Vector3d& p_W) const {
  QUADLOOP_CHECK(has_inflated_distance(),
                 "planning map: built without the inflated distance field (PlanningMapFields)");
  const Eigen::Vector3i c = inflated.CellOf(p_W);
  if (!inflated.InBounds(c)) return 0.0;
  return inflated_distance_m[static_cast<std::size_t>(inflated.Index(c))];
}

double PlanningMap::InflatedDistanceBelow(const Eigen::Vector3d& p_W, double limit_m) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(limit_m > 0.0)) return kInf;
  const Eigen::Vector3i c = inflated.CellOf(p_W);
  if (!inflated.InBounds(c)) return 0.0 < limit_m ? 0.0 : kInf;
  const double res = resolution();
  const std::size_t ci = static_cast<std::size_t>(inflated.Index(c));
  if (has_inflated_distance()) {
    const double d = inflated_distance_m[ci];
    return d < limit_m ? d : kInf;
  }
  if (inflated.data()[ci] != kFree) return 0.0;
  // Lower bound: no inflated cell centre is nearer than the raw distance minus the reach.
  if (raw_distance_m[ci] - InflationReach() >= limit_m) return kInf;
  // Every cell whose centre offset k (cells) may have |k| res < limit: |k|^2 <= (limit/res)^2,
  // with one cell^2 of slack against rounding; the result is checked against the limit below.
  const double reach_cells = limit_m / res;
  const double r2 = reach_cells * reach_cells + 1.0;
  const int r = static_cast<int>(std::floor(std::sqrt(r2)));
  const Eigen::Vector3i& size = inflated.size();
  const std::vector<std::int8_t>& cells = inflated.data();
  const int nz = dim() == 3 ? r : 0;
  std::int64_t best = -1;
  for (int dz = -nz; dz <= nz; ++dz) {
    const int z = c.z() + dz;
    if (z < 0 || z >= size.z()) continue;
    for (int dy = -r; dy <= r; ++dy) {
      const int y = c.y() + dy;
      if (y < 0 || y >= size.y()) continue;
      const std::int64_t yz2 =
          static_cast<std::int64_t>(dy) * dy + static_cast<std::int64_t>(dz) * dz;
      if (static_cast<double>(yz2) > r2) continue;
      const std::int64_t row = (static_cast<std::int64_t>(z) * size.y() + y) * size.x();
      const int x0 = std::max(0, c.x() - r), x1 = std::min(size.x() - 1, c.x() + r);
      for (int x = x0; x <= x1; ++x) {
        if (cells[static_cast<std::size_t>(row + x)] == kFree) continue;
        const std::int64_t dx = x - c.x();
        const std::int64_t q = dx * dx + yz2;
        if (best < 0 || q < best) best = q;
      }
    }
  }
  if (best < 0) return kInf;
  const double d = std::sqrt(static_cast<double>(best)) * res;
  return d < limit_m ? d : kInf;
}

double PlanningMap::InterpolatedClearance(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3i c0 = raw.CellOf(p_W);
  if (!raw.InBounds(c0)) return 0.0;
  // Continuous cell coordinate relative to cell centres.
  const Eigen::Vector3d u =
      (p_W - raw.origin()) / raw.resolution() - Eigen::Vector3d::Constant(0.5);
  const int dims = raw.dim();
  Eigen::Vector3i base;
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i) {
    if (i >= dims) {
      base[i] = 0;
      w[i] = 0.0;
      continue;
    }
    const double fl = std::floor(u[i]);
    base[i] = static_cast<int>(fl);
    w[i] = u[i] - fl;
  }
  double sum = 0.0;
  const int corners = dims == 3 ? 8 : 4;
  for (int m = 0; m < corners; ++m) {
    Eigen::Vector3i c = base;
    double weight = 1.0;
    for (int i = 0; i < dims; ++i) {
      const int bit = (m >> i) & 1;
      c[i] += bit;
      weight *= bit ? w[i] : 1.0 - w[i];
    }
    // Clamp corners at the border into the grid (the value of the nearest edge cell).
    for (int i = 0; i < 3; ++i) c[i] = std::max(0, std::min(raw.size()[i] - 1, c[i]));
    const double d = raw_distance_m[static_cast<std::size_t>(raw.Index(c))];
    if (!std::isfinite(d)) return Clearance(p_W);
    sum += weight * d;
  }
  return sum;
}

namespace {
// The cap of a field in whole cells for SquaredDistanceTransformCells (0: exact), at least
// min_cells; cap_m / res rounded up.
int CapCells(double cap_m, double res, int min_cells) {
  if (!(cap_m < std::numeric_limits<double>::infinity())) return 0;
  QUADLOOP_CHECK(cap_m > 0.0, "planning map: a distance cap must be > 0 m");
  const double cells = std::ceil(cap_m / res - 1e-9);
  if (cells > 1e6) return 0;  // beyond any window: exact
  return std::max(min_cells, static_cast<int>(cells));
}
// The cap in m that a field of cap_cells holds (+infinity for 0).
double CapMetres(int cap_cells, double res) {
  return cap_cells == 0 ? std::numeric_limits<double>::infinity() : cap_cells * res;
}

// Squared cell distances are integers: the slack makes the radius an inclusive bound.
double InflationSquaredCells(double robot_radius_m, double res) {
  const double r_cells = robot_radius_m / res;
  return r_cells * r_cells + 1e-9;
}
}  // namespace

double PlanningMap::InflationReach() const {
  // Inflated cells have a squared raw distance <= r2 cells^2; the margin covers the rounding of
  // the sqrt and the scaling below (relative 1e-15 of a few metres).
  return std::sqrt(InflationSquaredCells(robot_radius_m, resolution())) * resolution() + 1e-9;
}

namespace {
// The inflated map's own field if `fields` asks for it (capped as it says), else none.
void BuildInflatedField(const PlanningMapFields& fields, PlanningMap* map) {
  std::vector<double>& di = map->inflated_distance_m;
  map->inflated_distance_cap_m = std::numeric_limits<double>::infinity();
  if (!fields.inflated_distance) {
    di.clear();  // keeps the capacity for a later build that asks for it
    return;
  }
  const double res = map->resolution();
  const int cap = CapCells(fields.inflated_distance_cap_m, res, 1);
  map->inflated_distance_cap_m = CapMetres(cap, res);
  SquaredDistanceTransformCells(map->inflated, false, &di, nullptr, cap);
  SqrtTimes(di.data(), di.size(), res);
}
}  // namespace

PlanningMap BuildPlanningMap(const OccupancyGrid& raw, double robot_radius_m,
                             bool unknown_is_occupied, PlanningMapFields fields) {
  PlanningMap map;
  BuildPlanningMap(raw, robot_radius_m, unknown_is_occupied, &map, fields);
  return map;
}

void BuildPlanningMap(const OccupancyGrid& raw, double robot_radius_m, bool unknown_is_occupied,
                      PlanningMap* map_ptr, PlanningMapFields fields) {
  if (raw.dim() != 2 && raw.dim() != 3) {
    throw std::invalid_argument("BuildPlanningMap: empty grid");
  }
  if (!(robot_radius_m >= 0.0) || !std::isfinite(robot_radius_m)) {
    throw std::invalid_argument("robot_radius: " + std::to_string(robot_radius_m) +
                                ": allowed >= 0");
  }
  PlanningMap& map = *map_ptr;
  map.raw = raw;
  map.robot_radius_m = robot_radius_m;
  map.unknown_is_occupied = unknown_is_occupied;
  const double res = raw.resolution();
  // Squared cell distances in place, thresholded for the ball inflation, then converted to m.
  std::vector<double>& d = map.raw_distance_m;
  TransformBox box;
  const double r2 = InflationSquaredCells(robot_radius_m, res);
  // A capped field inflates as the exact one does if cap^2 > r2.
  const int cap =
      CapCells(fields.distance_cap_m, res, static_cast<int>(std::floor(std::sqrt(r2))) + 1);
  map.distance_cap_m = CapMetres(cap, res);
  SquaredDistanceTransformCells(raw, unknown_is_occupied, &d, &box, cap);
  if (map.inflated.dim() != raw.dim() || map.inflated.size() != raw.size() ||
      map.inflated.origin() != raw.origin() || map.inflated.resolution() != res) {
    map.inflated = OccupancyGrid(raw.dim(), raw.origin(), raw.size(), res, kFree);
  }
  std::vector<std::int8_t>& infl = map.inflated.mutable_data();
  // Outside the transform's box every cell is an obstacle: 0 m, inflated.
  std::fill(infl.begin(), infl.end(), kOccupied);
  if (!box.empty()) {
    const int nx = raw.size().x(), ny = raw.size().y();
    const std::size_t len = static_cast<std::size_t>(box.hi[0] - box.lo[0] + 1);
    for (int z = box.lo[2]; z <= box.hi[2]; ++z) {
      for (int y = box.lo[1]; y <= box.hi[1]; ++y) {
        // One row of the box; in locals, so that the byte stores do not reload the pointers.
        const std::size_t row = (static_cast<std::size_t>(z) * ny + y) * nx + box.lo[0];
        double* dr = d.data() + row;
        std::int8_t* ir = infl.data() + row;
        for (std::size_t i = 0; i < len; ++i) ir[i] = dr[i] <= r2 ? kOccupied : kFree;
        SqrtTimes(dr, len, res);
      }
    }
  }
  BuildInflatedField(fields, &map);
}

void BuildKnownSpaceMap(const PlanningMap& optimistic, PlanningMap* map_ptr,
                        PlanningMapFields fields) {
  if (optimistic.unknown_is_occupied) {
    throw std::invalid_argument(
        "BuildKnownSpaceMap: the optimistic map counts unknown cells "
        "occupied already");
  }
  PlanningMap& map = *map_ptr;
  map.raw = optimistic.raw;
  map.robot_radius_m = optimistic.robot_radius_m;
  map.unknown_is_occupied = true;
  map.inflated = optimistic.inflated;
  const std::vector<std::int8_t>& raw = map.raw.data();
  std::vector<std::int8_t>& infl = map.inflated.mutable_data();
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] == kUnknown) infl[i] = kOccupied;
  }
  // Nearest occupied-or-unknown cell: a cell c is at least d(c) - reach from an inflated obstacle
  // (triangle inequality through its raw obstacle) and at least d(c) from an unknown cell.
  const double res = map.raw.resolution();
  const int cap = CapCells(fields.distance_cap_m, res, 1);
  map.distance_cap_m = CapMetres(cap, res);
  SquaredDistanceTransformCells(map.raw, true, &map.raw_distance_m, nullptr, cap);
  SqrtTimes(map.raw_distance_m.data(), map.raw_distance_m.size(), res);
  BuildInflatedField(fields, &map);
}

}  // namespace quadloop::planner
