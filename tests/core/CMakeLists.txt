heliadapt_add_test(core_test SOURCES config_test.cc config_limits_test.cc atomic_file_test.cc signals_test.cc progress_test.cc
  results_folder_test.cc sha256_test.cc units_test.cc LIBS heliadapt::core)
heliadapt_add_test(core_cli_test SOURCES config_cli_test.cc LIBS heliadapt::core)
