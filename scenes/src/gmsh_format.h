#pragma once
// What the gmsh readers of every version share: the element type table, $PhysicalNames, and
// skipping sections they do not need. Internal to softcut::scenes.
// Reference: gmsh reference manual, section "MSH file format" (versions 4.1, 2.2 and 1).

#include <string_view>

#include "file_cursor.h"
#include "mesh_file_builder.h"

namespace softcut::scenes::detail {

struct GmshElementType {
  enum class Kind { linear_tet, higher_order_tet, other };
  int node_count = 0;
  int dimension = 0;
  Kind kind = Kind::other;
};

// The gmsh element type number `type`, or fails at the cursor's last item if gmsh defines none.
GmshElementType gmsh_element_type(int type, const FileCursor& cursor);

// Fails for a second-order tet: dropping it would silently lose volume.
[[noreturn]] void refuse_higher_order_tet(int type, const FileCursor& cursor,
                                          const FileLocation& where);

// After "$PhysicalNames": reads the names up to and including "$EndPhysicalNames".
void read_gmsh_physical_names(FileCursor& cursor, MeshFileBuilder& builder);

// After the section header `section` (e.g. "$Periodic"): skips to just past its end marker.
void skip_gmsh_section(FileCursor& cursor, std::string_view section);

// A section of version 2.x or 4.1 other than $Nodes, $Elements and (4.1) $Entities: reads
// $PhysicalNames, skips unknown sections ($Periodic, $NodeData, ...), and fails on a second
// $MeshFormat or on anything that is not a section header.
void read_other_gmsh_section(FileCursor& cursor, std::string_view section, MeshFileBuilder& builder);

// Versions 1 and 2.x (after the header) and 4.1 (after the header).
MeshFileData read_gmsh1(FileCursor& cursor);
MeshFileData read_gmsh2(FileCursor& cursor, bool binary);
MeshFileData read_gmsh4(FileCursor& cursor, bool binary);

}  // namespace softcut::scenes::detail
