#pragma once
// PNG pictures of a tet mesh in its current shape, drawn by gnuplot (Debian's gnuplot-nox, cairo
// PNG terminal, no display needed): the boundary triangles as lit polygons in depth order.
//
// Two views: the surface of the body, and a cut-away that keeps only the tets whose centroid lies
// behind a plane ((c - point) . normal <= 0) and shows their boundary, so the inside of the mesh
// (the core, a cut's faces) is seen where the plane opened it. Faces of the body's own boundary
// (the organ surface, and faces a cut has separated) are drawn in `surface_color`, faces the
// cut-away exposes in `inside_color`.
//
// The picture is written through AtomicFile. With SOFTCUT_KEEP_PICTURE_DATA set in the
// environment, gnuplot's script and data stay in the temp folder (softcut-picture-*), for
// debugging a picture. Throws std::runtime_error naming the file if gnuplot
// cannot be run or fails, std::invalid_argument for inconsistent arguments.

#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "softcut/fem/tet_mesh.h"

namespace softcut::scenes {

struct CutAwayPlane {
  fem::Vec3 point = fem::Vec3::Zero();
  fem::Vec3 normal = fem::Vec3::UnitY();
};

struct PictureOptions {
  int width = 800;
  int height = 500;
  // gnuplot's `set view rot_x, rot_z, scale` (degrees).
  double view_rotation_x = 55.0;
  double view_rotation_z = 25.0;
  double zoom = 1.5;
  std::optional<CutAwayPlane> cut_away;
  std::string surface_color = "#d08070";
  std::string inside_color = "#e8c8a0";
  std::string title;
};

// Draws `mesh` at `positions` (one per node; empty = rest positions) into the PNG `file`.
void write_mesh_picture(const std::filesystem::path& file, const fem::TetMesh& mesh,
                        std::span<const fem::Vec3> positions, const PictureOptions& options = {});

}  // namespace softcut::scenes
