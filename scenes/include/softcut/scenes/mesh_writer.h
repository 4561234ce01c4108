#pragma once
// Mesh writers: VTK XML (.vtu) frames with point and cell data, the ParaView collection (.pvd)
// that lists them, gmsh 4.1 ASCII and legacy VTK. Every write goes through AtomicFile, so an
// interrupted run never leaves a half-written file. Failures to write throw std::runtime_error
// naming the file; inconsistent arguments throw std::invalid_argument.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "softcut/fem/tet_mesh.h"

namespace softcut::scenes {

// A per-node array: values.size() == components * num_nodes, node-major (node 0's components
// first).
struct PointField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// A per-tet array over the live tets in increasing id order (the order write_vtu writes them):
// values.size() == components * num_tets.
struct CellField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

struct VtuFields {
  std::vector<PointField> point_data;
  std::vector<CellField> cell_data;
};

// Writes the live tets (dead slots skipped) and all nodes (ids kept, so point data lines up with
// the node ids), at `positions` (one per node; empty = rest positions). Always adds the cell
// array "tet_id" (Int32) with each tet's slot id; a cell field may not use that name. Coordinates
// and fields are written as raw double arrays in appended binary, so reading back is bit-exact.
void write_vtu(const std::filesystem::path& file, const fem::TetMesh& mesh,
               std::span<const fem::Vec3> positions = {}, const VtuFields& fields = {});

// One frame of a ParaView collection; `file` is relative to the .pvd.
struct PvdEntry {
  double time = 0.0;
  std::string file;
};
void write_pvd(const std::filesystem::path& file, std::span<const PvdEntry> entries);

// gmsh 4.1 ASCII: all nodes (tags 1..num_nodes in id order), the live tets renumbered 1..num_tets
// in increasing id order, in one volume entity. Coordinates are written in shortest round-trip
// form, so reading back is bit-exact.
void write_msh41(const std::filesystem::path& file, const fem::TetMesh& mesh);

// Legacy VTK unstructured grid (binary, so bit-exact), the same content as write_vtu without
// fields.
void write_vtk_legacy(const std::filesystem::path& file, const fem::TetMesh& mesh);

// By extension: .vtu, .msh (4.1 ASCII), .vtk (legacy). Another extension is an InputError.
void write_mesh(const std::filesystem::path& file, const fem::TetMesh& mesh);

}  // namespace softcut::scenes
