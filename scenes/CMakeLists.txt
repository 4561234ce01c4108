softcut_library(scenes
  SOURCES
    # ---- mesh files ----
    src/input_error.cpp
    src/file_cursor.cpp
    src/mesh_file_builder.cpp
    src/mesh_reader.cpp
    src/gmsh_format.cpp
    src/gmsh2_reader.cpp
    src/gmsh4_reader.cpp
    src/tetgen_reader.cpp
    src/medit_reader.cpp
    src/vtk_readers.cpp
    src/atomic_file.cpp
    src/mesh_writer.cpp
    src/vtk_writers.cpp
    src/msh_writer.cpp
    src/pvd_writer.cpp
    # ---- end mesh files ----
    # ---- scenes ----
    src/json_reader.cpp
    src/scene.cpp
    src/run_output.cpp
    src/scene_builder.cpp
    src/mesh_picture.cpp
  PUBLIC_DEPENDS softcut::fem softcut::coupling nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS ${VTK_LIBRARIES}
)
vtk_module_autoinit(TARGETS softcut_scenes MODULES ${VTK_LIBRARIES})

# ---- cli ----
add_executable(softcut cli/main.cpp cli/info_command.cpp cli/convert_command.cpp cli/validate_command.cpp cli/run_command.cpp cli/render_command.cpp)
target_link_libraries(softcut PRIVATE softcut::scenes nlohmann_json::nlohmann_json softcut_compile_options)
target_compile_definitions(softcut PRIVATE SOFTCUT_VERSION="${PROJECT_VERSION}")
# The CLI lands at the top of the build tree: ./build/softcut, as the README says.
set_target_properties(softcut PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
