// Loading triangle meshes from OBJ, STL (ascii and binary) and OFF files.
#pragma once

#include <graspsim/planner/mesh.h>

#include <string>
#include <vector>

namespace gs {

struct MeshLoadOptions {
  double scale = 1.0;  // multiplies every coordinate (file units -> metres); must be finite > 0
};

struct MeshLoadResult {
  TriangleMesh mesh;
  std::vector<std::string> warnings;  // e.g. open mesh, implausible size, dropped faces; each
                                      // starts with "mesh '<path>': "; never printed here
};

// Loads path (format from the extension, case-insensitive: .obj .stl .off); mesh.name is the
// file stem. Polygons are fan-triangulated. Throws InputError naming the file and the problem
// for a bad scale, a missing or unreadable file, an unknown extension, a parse error (with
// line number and the offending text quoted), NaN/inf coordinates (which vertex, which line),
// an out-of-range index, an empty mesh (no vertices or no faces), or when every face is
// degenerate.
//
// Format details:
// - OBJ: `v x y z [w]` (extra values such as vertex colours are ignored), `f` with `i`,
//   `i/j`, `i//k`, `i/j/k` and negative (relative) indices, polygons; vt/vn/vp/o/g/s/usemtl/
//   mtllib/l/p, comments and blank lines are ignored; CRLF is accepted; other statements are
//   ignored with a warning.
// - OFF: header `OFF` (also `COFF`, `NOFF`, ... whose extra per-vertex values are ignored),
//   counts on the header line or the next one, `#` comments, faces `k i1 .. ik` (0-based).
// - STL: binary when the size is exactly 84 + 50 n (n from bytes 80..83), even if the file
//   starts with "solid"; otherwise ascii when it starts with "solid". STL has no shared
//   vertices, so vertices with exactly equal coordinates are merged to recover connectivity
//   (no tolerance). OBJ and OFF vertices are never welded: coincident vertices stay distinct.
//
// Clean-up (reported in warnings): faces with a repeated vertex index or non-finite area are
// dropped; faces with zero area (area <= 1e-12 * bbox_diagonal^2, collinear) are dropped unless
// dropping one would turn an edge into a boundary edge (scans close seams between coincident
// vertices with such faces: they are kept so the mesh stays closed). If no face survives, it is
// an error. A closed, consistently wound mesh with negative signed volume has all faces flipped.
// Warnings also report open meshes (boundary edge count), non-manifold and inconsistently wound
// edges, unused vertices, and a max extent above 3 m or below 5 mm (suggesting the scale option).
MeshLoadResult load_mesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace gs
