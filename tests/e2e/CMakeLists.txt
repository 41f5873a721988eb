heliadapt_add_test(cli_test SOURCES cli_test.cc)
heliadapt_add_test(scenario_cli_test SOURCES scenario_cli_test.cc)
heliadapt_add_test(mrac_family_cli_test SOURCES mrac_family_cli_test.cc)
heliadapt_add_test(time_margins_cli_test SOURCES time_margins_cli_test.cc)
heliadapt_add_test(docs_commands_cli_test SOURCES docs_commands_cli_test.cc)
heliadapt_add_test(user_errors_cli_test SOURCES user_errors_cli_test.cc)

# find_package(heliadapt) from an installed tree, linking heliadapt::design.
add_test(NAME PackageTest.FindPackageAndLinkDesign
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(PackageTest.FindPackageAndLinkDesign PROPERTIES
  LABELS e2e TIMEOUT 300)  # the script's exit code decides: it checks every output itself
heliadapt_add_test(golden_trace_cli_test SOURCES golden_trace_cli_test.cc)

# A 4-shard campaign on a single-node Slurm started by the test (tests/e2e/slurm_campaign_test.sh).
add_test(NAME SlurmCampaign.FourShardsMergeToTheOneProcessCampaign
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh $<TARGET_FILE:heliadapt> ${PROJECT_SOURCE_DIR})
set_tests_properties(SlurmCampaign.FourShardsMergeToTheOneProcessCampaign PROPERTIES
  LABELS "e2e;slurm" TIMEOUT 900 RUN_SERIAL TRUE)

# The hostile-input campaign (tests/e2e/hostile): about a minute; `ctest -LE hostile` leaves it
# out, HELIADAPT_HOSTILE_FULL=1 runs the long version.
add_executable(hostile_campaign_cli_test hostile/hostile_campaign_cli_test.cc)
target_compile_options(hostile_campaign_cli_test PRIVATE ${HELIADAPT_WARNINGS})
target_link_libraries(hostile_campaign_cli_test PRIVATE yaml-cpp nlohmann_json::nlohmann_json heliadapt_test_support
  GTest::gtest_main)
add_dependencies(hostile_campaign_cli_test heliadapt)
gtest_discover_tests(hostile_campaign_cli_test PROPERTIES LABELS "e2e;hostile" TIMEOUT 900 DISCOVERY_TIMEOUT 60)
