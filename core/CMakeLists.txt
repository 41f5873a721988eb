configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/core/version.h @ONLY)
heliadapt_add_module(core
  SOURCES atomic_file.cc basis.cc config.cc data_path.cc error.cc input_file.cc progress.cc report.cc results_folder.cc
          sha256.cc signals.cc suggest.cc units.cc yaml_scan.cc
  DEPENDS yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen)
target_include_directories(heliadapt_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
install(FILES ${PROJECT_BINARY_DIR}/generated/core/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/heliadapt/core)
