# Exported CMake package: find_package(heliadapt) then link heliadapt::design (or any module).
include(CMakePackageConfigHelpers)
set(HELIADAPT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/heliadapt)
install(EXPORT heliadaptTargets NAMESPACE heliadapt:: DESTINATION ${HELIADAPT_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/heliadaptConfig.cmake.in
  ${PROJECT_BINARY_DIR}/heliadaptConfig.cmake INSTALL_DESTINATION ${HELIADAPT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/heliadaptConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/heliadaptConfig.cmake
  ${PROJECT_BINARY_DIR}/heliadaptConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindHeliadaptSPQR.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindHeliadaptSLICOT.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindHeliadaptMatio.cmake
  DESTINATION ${HELIADAPT_CMAKE_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/heli_model/params DESTINATION ${CMAKE_INSTALL_DATADIR}/heliadapt/heli_model)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples DESTINATION ${CMAKE_INSTALL_DATADIR}/heliadapt)
