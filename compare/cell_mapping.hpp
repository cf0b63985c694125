#pragma once
// Mapping cell data of a CFD mesh onto the compare grid: box cells (blockMesh,
// castellated snappyHexMesh) and cells whose cross-section is a polygon.
//
// The mapping is conservative: each grid cell gets the area-weighted average
// (3D: volume-weighted, through the depth) of the CFD cells overlapping it, so integrals are preserved (sum of value x
// area is the same on both sides, over the area the mesh covers). A field
// constant over the mesh maps exactly; on a grid that coincides with the mesh
// every cell value maps exactly. It is computed once from the geometry and
// applied to every field (preCICE's habit). Overlaps under a millionth of a
// grid cell are dropped: VTK hands mesh points back in single precision, and a
// cell edge 1e-9 m off a grid line must not make a sliver of overlap.

#include <vector>

#include "geometry/box.hpp"
#include "geometry/grid.hpp"

namespace diefill::compare {

// Area of the part of `polygon` inside `box` (Sutherland-Hodgman: the clip
// window is convex, so the clipped ring's area is exact even for a concave polygon).
double clipped_area(const std::vector<geometry::Vec2>& polygon, const geometry::Box& box);

class CellMapping {
 public:
  // `cells`: each CFD cell's extent in x and y (blockMesh cells are axis-aligned
  // rectangles). `depth_share`: each cell's z extent over the mesh's, so that a
  // 3D mesh maps to its averages over the depth (its volume-weighted column
  // averages); empty: every cell spans the whole depth (a 2D mesh).
  // `sections`: where a cell's cross-section in x-y is not its box (a cell cut
  // by a slanted face), that polygon, counter-clockwise or not; an empty
  // polygon, or none at all, for a box cell. A polygon's overlap with a grid
  // cell is its clipped area, exact for any simple polygon.
  CellMapping(const std::vector<geometry::Box>& cells, const geometry::UniformGrid& grid,
              const std::vector<double>& depth_share = {},
              const std::vector<std::vector<geometry::Vec2>>& sections = {});

  // Per grid cell, the area- (3D: volume-) weighted average of `values` (one
  // per CFD cell); NaN where no CFD cell overlaps.
  std::vector<double> apply(const std::vector<double>& values) const;
  // Per grid cell, the area the CFD mesh covers in it (3D: its volume there over the mesh's depth).
  const std::vector<double>& covered_area() const { return covered_; }

 private:
  struct Weight {
    int grid_cell;
    int source_cell;
    double area;
  };
  std::vector<Weight> weights_;
  std::vector<double> covered_;
};

}  // namespace diefill::compare
