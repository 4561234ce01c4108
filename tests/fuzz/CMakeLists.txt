# libFuzzer targets, one per mesh reader (SOFTCUT_BUILD_FUZZERS=ON with clang). See README.md.
#
# The readers and the part of fem they build on (TetMesh and its validate()) are compiled again
# here, into softcut_fuzz_readers, with the fuzzer's coverage instrumentation and ASan + UBSan, so
# that what libFuzzer explores and what the sanitizers check is that code itself; VTK is linked as
# it is. (Not linking softcut::fem also keeps the fuzzers independent of the rest of fem.)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SOFTCUT_BUILD_FUZZERS needs clang: configure with CXX=clang++")
endif()

set(SOFTCUT_FUZZ_SANITIZERS address,undefined)
set(SOFTCUT_FUZZ_COMPILE_FLAGS -g -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

set(scenes_dir ${PROJECT_SOURCE_DIR}/scenes)
add_library(softcut_fuzz_readers STATIC
  ${scenes_dir}/src/input_error.cpp
  ${scenes_dir}/src/file_cursor.cpp
  ${scenes_dir}/src/mesh_file_builder.cpp
  ${scenes_dir}/src/mesh_reader.cpp
  ${scenes_dir}/src/gmsh_format.cpp
  ${scenes_dir}/src/gmsh2_reader.cpp
  ${scenes_dir}/src/gmsh4_reader.cpp
  ${scenes_dir}/src/tetgen_reader.cpp
  ${scenes_dir}/src/medit_reader.cpp
  ${scenes_dir}/src/vtk_readers.cpp
  ${PROJECT_SOURCE_DIR}/fem/src/tet_mesh.cpp
  ${PROJECT_SOURCE_DIR}/fem/src/tet_mesh_validate.cpp)
target_include_directories(softcut_fuzz_readers
  PUBLIC ${scenes_dir}/include ${scenes_dir}/src ${PROJECT_SOURCE_DIR}/fem/include)
target_link_libraries(softcut_fuzz_readers
  PUBLIC Eigen3::Eigen
  PRIVATE softcut_compile_options ${VTK_LIBRARIES})
target_compile_options(softcut_fuzz_readers PRIVATE
  -fsanitize=fuzzer-no-link,${SOFTCUT_FUZZ_SANITIZERS} ${SOFTCUT_FUZZ_COMPILE_FLAGS})
vtk_module_autoinit(TARGETS softcut_fuzz_readers MODULES ${VTK_LIBRARIES})

# softcut_add_fuzzer(NAME SOURCE): a libFuzzer executable fuzz_NAME.
function(softcut_add_fuzzer name source)
  add_executable(fuzz_${name} ${source} fuzz_support.cpp)
  target_link_libraries(fuzz_${name} PRIVATE softcut_fuzz_readers softcut_compile_options ${VTK_LIBRARIES})
  target_compile_options(fuzz_${name} PRIVATE
    -fsanitize=fuzzer,${SOFTCUT_FUZZ_SANITIZERS} ${SOFTCUT_FUZZ_COMPILE_FLAGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${SOFTCUT_FUZZ_SANITIZERS})
endfunction()

softcut_add_fuzzer(gmsh gmsh_fuzzer.cpp)
softcut_add_fuzzer(tetgen tetgen_fuzzer.cpp)
softcut_add_fuzzer(medit medit_fuzzer.cpp)
softcut_add_fuzzer(vtk_legacy vtk_legacy_fuzzer.cpp)
softcut_add_fuzzer(vtu vtu_fuzzer.cpp)
