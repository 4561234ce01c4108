#pragma once
// read_mesh: tetrahedral meshes from the common mesh file formats.
//
// Formats, chosen by the file extension:
//   .msh         gmsh. The version is read from the file: v1 ($NOD/$ELM), 2.x ASCII and binary,
//                4.1 ASCII and binary ($Entities, node and element blocks). $PhysicalNames gives
//                group names. Other sections ($Periodic, $NodeData, ...) are skipped.
//                Version 4.0 and 3 are refused (re-save as 4.1 or 2.2).
//   .node/.ele   TetGen. Either name may be given; the sibling with the same stem is read too.
//                Indices are 0- or 1-based, as the .node file's first point number says. The
//                first region attribute of a tet, when integral, is its physical tag.
//   .vtk         legacy VTK unstructured grid, ASCII or binary (through vtkUnstructuredGridReader).
//   .vtu         VTK XML unstructured grid (through vtkXMLUnstructuredGridReader).
//   .mesh        Medit ASCII: Vertices and Tetrahedra (their reference is the physical tag);
//                Medit's other keywords are skipped; an unknown word is an error (a misspelt or
//                cut-off "Tetrahedra" must not silently drop its records).
// For .vtk and .vtu a cell data array "gmsh:physical" (as meshio writes it), if present, gives
// the physical tags.
//
// What is counted, not refused:
//   - Cells that are not linear tets (points, lines, triangles, quads, hexahedra, ...) are
//     skipped and counted in skipped_cells; their nodes still join their physical groups.
//   - Negatively oriented tets (det(p1 - p0, p2 - p0, p3 - p0) < 0) are made positive by swapping
//     their last two nodes, and counted in reoriented_tets.
//   - Nodes that no tet uses are kept (node ids follow the file order).
//
// What is an error (one InputError naming the file, the line or byte offset, and the problem;
// the mesh is never returned half-filled):
//   - unreadable file, unknown extension, unknown or unsupported format version;
//   - truncated file, missing or misplaced section, a count that disagrees with the records,
//     a declared count larger than the rest of the file could hold (checked before allocating);
//   - a token that is not the expected number, binary data that fails the endianness check;
//   - a node number given twice, an element referring to a node that does not exist, a tet
//     using a node twice, a NaN or Inf coordinate;
//   - a zero-volume tet: |6V| <= 1e-14 * Lmax^3 (Lmax its longest edge), or 6V exactly 0;
//   - two tets with the same node set;
//   - tets that do not fit together (a face in three tets, tets overlapping across a face, a
//     boundary with a hole or a T-junction), as TetMesh::validate() finds them; a boundary that is
//     non-manifold at an edge or a vertex is accepted (it is not corrupt data, and cut meshes
//     written with removed tets have it);
//   - VTK structures that disagree (cell offsets, the cell types count, FIELD blocks VTK cannot
//     read), checked before VTK's own reader sees them;
//   - second-order tets (10 or more nodes): refused rather than silently dropped or linearised;
//   - a file with no tets at all.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "softcut/fem/tet_mesh.h"
#include "softcut/scenes/input_error.h"

namespace softcut::scenes {

// A gmsh physical group as a node set: every node of every cell of the group, of any dimension.
struct PhysicalGroup {
  int dimension = 0;
  int tag = 0;
  std::string name;                // from $PhysicalNames; empty if the file names none
  std::vector<fem::NodeId> nodes;  // sorted, unique
};

struct MeshFileData {
  fem::TetMesh mesh;
  std::vector<int> tet_physical_tag;            // per tet id, 0 where the file gives none
  std::vector<PhysicalGroup> physical_groups;   // sorted by (dimension, tag)
  std::size_t skipped_cells = 0;                // non-tet cells skipped
  std::size_t reoriented_tets = 0;              // negatively oriented tets flipped to positive
  std::string format;  // "gmsh 1", "gmsh 2.2 ascii", "gmsh 4.1 binary", "tetgen", "vtk legacy",
                       // "vtu", "medit"
  // Set when the tets do not fit together (a face in three tets, tets overlapping across a face,
  // a boundary with a hole): the error read_mesh raises unless MeshReadOptions accepts it.
  std::optional<InputError> misfit;
};

struct MeshReadOptions {
  // false: read a mesh whose tets do not fit together, e.g. a deformed frame with inverted tets
  // folded over their neighbours, to draw it (softcut render --no-check); never to simulate.
  bool require_fit = true;
};

// Reads `file`, choosing the format by its extension (see above). Node ids are contiguous and
// 0-based in file order; tet ids are 0-based in file order of the tets.
// Throws InputError for every bad file.
MeshFileData read_mesh(const std::filesystem::path& file, const MeshReadOptions& options = {});

}  // namespace softcut::scenes
