#pragma once
// MeshFileBuilder: collects what a mesh reader parsed (nodes by file number, tets and group cells
// by file node numbers) and turns it into a checked MeshFileData. All checks that are common to
// every format live here: unknown or repeated nodes, non-finite coordinates, zero-volume and
// duplicate tets, orientation, and finally TetMesh::validate() on the whole mesh (so a reader
// never returns a mesh that fails it). Internal to softcut::scenes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "file_cursor.h"
#include "softcut/scenes/mesh_reader.h"

namespace softcut::scenes::detail {

class MeshFileBuilder {
 public:
  // `nodes_source` and `elements_source` name the files the nodes and the cells come from (the
  // same file except for TetGen); `element_word` names a cell in messages ("element", "cell").
  MeshFileBuilder(std::string nodes_source, std::string elements_source, std::string element_word);

  // Fails at once on a non-finite coordinate or a node number given twice.
  void add_node(std::int64_t file_number, const fem::Vec3& position, const FileLocation& where);
  // A linear tet, by the file's node numbers; resolved and checked in finish().
  void add_tet(std::int64_t element_number, const std::array<std::int64_t, 4>& file_nodes,
               int physical_tag, const FileLocation& where);
  void count_skipped_cells(std::size_t count = 1) { skipped_cells_ += count; }
  // The nodes of a cell (of any dimension) that belongs to physical group (dimension, tag).
  void add_group_cell(int dimension, int tag, std::span<const std::int64_t> file_nodes,
                      std::int64_t element_number, const FileLocation& where);
  void name_group(int dimension, int tag, std::string name);
  void reserve_nodes(std::size_t count) { positions_.reserve(count); }
  void reserve_tets(std::size_t count) { tets_.reserve(count); }

  // Checks the tets (InputError at the first bad one, in file order) and builds the result.
  MeshFileData finish(std::string format);

 private:
  struct RawTet {
    std::array<std::int64_t, 4> file_nodes;
    std::int64_t element_number;
    int physical_tag;
    FileLocation where;
  };
  struct GroupReference {
    std::pair<int, int> group;  // (dimension, tag)
    std::int64_t file_node;
    std::int64_t element_number;
    FileLocation where;
  };

  fem::NodeId resolve(std::int64_t file_node, std::int64_t element_number,
                      const FileLocation& where) const;
  // The first problem validate() finds that makes the file unusable as a simulation mesh, as the
  // error to raise (read_mesh raises it unless told to accept the misfit), or nullopt.
  std::optional<InputError> misfit(const fem::TetMesh& mesh) const;
  [[noreturn]] void fail_element(std::int64_t element_number, const FileLocation& where,
                                 const std::string& problem) const;
  InputError element_error(std::int64_t element_number, const FileLocation& where,
                           const std::string& problem) const;

  std::string nodes_source_;
  std::string elements_source_;
  std::string element_word_;
  std::vector<fem::Vec3> positions_;
  std::vector<FileLocation> node_locations_;
  std::unordered_map<std::int64_t, fem::NodeId> node_of_file_number_;
  std::vector<RawTet> tets_;
  std::vector<GroupReference> group_references_;
  std::map<std::pair<int, int>, std::string> group_names_;
  std::size_t skipped_cells_ = 0;
};

}  // namespace softcut::scenes::detail
