# Finds SUNDIALS 6 (ARKODE, IDA, serial N_Vector) and defines SUNDIALS::arkode, SUNDIALS::ida,
# SUNDIALS::nvecserial. Debian 12's libsundials-dev ships no CMake package files.
find_path(SUNDIALS_INCLUDE_DIR sundials/sundials_config.h)
find_library(SUNDIALS_ARKODE_LIBRARY sundials_arkode)
find_library(SUNDIALS_IDA_LIBRARY sundials_ida)
find_library(SUNDIALS_NVECSERIAL_LIBRARY sundials_nvecserial)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SUNDIALS REQUIRED_VARS
  SUNDIALS_INCLUDE_DIR SUNDIALS_ARKODE_LIBRARY SUNDIALS_IDA_LIBRARY SUNDIALS_NVECSERIAL_LIBRARY)
if(SUNDIALS_FOUND)
  foreach(component arkode ida nvecserial)
    string(TOUPPER ${component} upper)
    if(NOT TARGET SUNDIALS::${component})
      add_library(SUNDIALS::${component} UNKNOWN IMPORTED)
      set_target_properties(SUNDIALS::${component} PROPERTIES
        IMPORTED_LOCATION "${SUNDIALS_${upper}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SUNDIALS_INCLUDE_DIR}")
    endif()
  endforeach()
endif()
mark_as_advanced(SUNDIALS_INCLUDE_DIR SUNDIALS_ARKODE_LIBRARY SUNDIALS_IDA_LIBRARY
  SUNDIALS_NVECSERIAL_LIBRARY)
