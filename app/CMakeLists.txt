# The command line: argument parsing and file writing over the scenario library.
add_executable(heliadapt
  main.cc command.cc cmd_info.cc cmd_trim.cc cmd_linearize.cc cmd_mfd.cc cmd_design.cc cmd_simulate.cc cmd_campaign.cc cmd_margins.cc)
target_include_directories(heliadapt PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(heliadapt PRIVATE ${HELIADAPT_WARNINGS})
target_link_libraries(heliadapt PRIVATE heliadapt::scenario CLI11::CLI11)
install(TARGETS heliadapt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
