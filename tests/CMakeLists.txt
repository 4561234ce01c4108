find_package(GTest REQUIRED)
include(GoogleTest)

# Directory of the real meshes made by others (../shared/data beside the checkout). Tests read
# SOFTCUT_EXTERNAL_DATA from the environment at run time; this is only the default.
set(SOFTCUT_DEFAULT_EXTERNAL_DATA "${PROJECT_SOURCE_DIR}/../shared/data")

add_library(softcut_test_support STATIC support/test_data.cpp)
target_include_directories(softcut_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(softcut_test_support PUBLIC GTest::gtest softcut::fem PRIVATE softcut_compile_options)
target_compile_definitions(softcut_test_support PRIVATE
  SOFTCUT_DEFAULT_EXTERNAL_DATA="${SOFTCUT_DEFAULT_EXTERNAL_DATA}"
  SOFTCUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# softcut_add_test(NAME SOURCES ... LIBS ... [LABELS ...]): one GoogleTest executable whose cases
# ctest lists one by one. Label `long` marks sweeps that CI skips (ctest -LE long).
function(softcut_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE softcut_test_support GTest::gtest_main softcut_compile_options ${ARG_LIBS})
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  set(environment "")
  if(SOFTCUT_SANITIZE)
    set(environment ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/support/lsan_suppressions.txt")
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "${labels}" ${environment}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(fem)
add_subdirectory(cutting)
add_subdirectory(coupling)
add_subdirectory(scenes)
add_subdirectory(cli)
if(SOFTCUT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
