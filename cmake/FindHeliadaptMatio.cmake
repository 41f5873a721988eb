# libmatio (Debian libmatio-dev) ships a pkg-config file but no CMake package: find it by hand.
# Defines HeliadaptMatio::matio.
find_path(HeliadaptMatio_INCLUDE_DIR matio.h)
find_library(HeliadaptMatio_LIBRARY matio)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(HeliadaptMatio REQUIRED_VARS HeliadaptMatio_INCLUDE_DIR HeliadaptMatio_LIBRARY)
if(HeliadaptMatio_FOUND AND NOT TARGET HeliadaptMatio::matio)
  add_library(HeliadaptMatio::matio INTERFACE IMPORTED)
  set_target_properties(HeliadaptMatio::matio PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${HeliadaptMatio_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${HeliadaptMatio_LIBRARY}")
endif()
