# Findlibsvm: libsvm (Debian's libsvm-dev ships no CMake or pkg-config file).
# Defines libsvm_FOUND and the imported target libsvm::libsvm.
find_library(LIBSVM_LIBRARY NAMES svm)
find_path(LIBSVM_INCLUDE_DIR NAMES libsvm/svm.h)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(libsvm REQUIRED_VARS LIBSVM_LIBRARY LIBSVM_INCLUDE_DIR)
if(libsvm_FOUND AND NOT TARGET libsvm::libsvm)
  add_library(libsvm::libsvm UNKNOWN IMPORTED)
  set_target_properties(libsvm::libsvm PROPERTIES
    IMPORTED_LOCATION "${LIBSVM_LIBRARY}" INTERFACE_INCLUDE_DIRECTORIES "${LIBSVM_INCLUDE_DIR}")
endif()
mark_as_advanced(LIBSVM_LIBRARY LIBSVM_INCLUDE_DIR)
