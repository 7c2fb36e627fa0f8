#pragma once
// Sector minima of a scan (ForestConfig::lidar_sector_minima): the scan's n beams split into N
// sectors of n / N consecutive beams, sector k holding beams [k n / N, (k + 1) n / N), that is
// the directions [360 k / N, 360 (k + 1) / N) degrees counter-clockwise from +x. One value per
// sector, its smallest: the nearest tree in that sector, whichever beam sees it.
#include <algorithm>

namespace tpgx::forest {

// Writes the `sectors` minima of scan[0, beams) into out[0, sectors). `sectors` divides `beams`.
// Exact: each minimum is one of the scan's own values, so minima of distances / range equal the
// minima of the distances divided by range, bit for bit.
inline void write_sector_minima(const double* scan, int beams, int sectors, double* out) {
  const int width = beams / sectors;
  for (int k = 0; k < sectors; ++k)
    out[k] = *std::min_element(scan + k * width, scan + (k + 1) * width);
}

}  // namespace tpgx::forest
