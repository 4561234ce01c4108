# Warnings and sanitizers for softcut's own targets only (no global flags).
add_library(softcut_compile_options INTERFACE)
target_compile_features(softcut_compile_options INTERFACE cxx_std_20)
target_compile_options(softcut_compile_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>)
if(SOFTCUT_SANITIZE)
  target_compile_options(softcut_compile_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(softcut_compile_options INTERFACE -fsanitize=address,undefined)
endif()

# softcut_library(NAME SOURCES ... DEPENDS ...): a static library softcut_NAME, alias softcut::NAME,
# with public headers under NAME/include.
function(softcut_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(softcut_${name} STATIC ${ARG_SOURCES})
  add_library(softcut::${name} ALIAS softcut_${name})
  target_include_directories(softcut_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(softcut_${name}
    PUBLIC ${ARG_PUBLIC_DEPENDS}
    PRIVATE softcut_compile_options ${ARG_PRIVATE_DEPENDS})
  target_compile_features(softcut_${name} PUBLIC cxx_std_20)
  set_target_properties(softcut_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
