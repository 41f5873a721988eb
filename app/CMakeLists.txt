add_executable(heliadapt
  main.cc command.cc stages.cc controllers.cc scenario.cc cmd_simulate.cc cmd_info.cc cmd_trim.cc cmd_linearize.cc cmd_mfd.cc cmd_design.cc)
target_include_directories(heliadapt PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(heliadapt PRIVATE ${HELIADAPT_WARNINGS})
target_link_libraries(heliadapt PRIVATE heliadapt::sim CLI11::CLI11)
install(TARGETS heliadapt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
