include(GoogleTest)

if(NEATPILOT_TESTS)
  find_package(GTest REQUIRED)

  # shared test helpers: capture file reader, replaying MSP peers
  add_library(np_test_support STATIC support/capture.cpp support/replay_fc.cpp support/run_process.cpp
    support/vfc_device.cpp support/pty_tcp_bridge.cpp support/blackbox_reader.cpp)
  target_include_directories(np_test_support PUBLIC support)
  target_link_libraries(np_test_support PUBLIC np_msp GTest::gtest PRIVATE np_warnings)
  target_compile_definitions(np_test_support PUBLIC
    NEATPILOT_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata")

  # ALONE: the test links its LIBS and GoogleTest only (the NEAT core's tests prove that the
  # library stands on its own)
  function(np_add_test name)
    cmake_parse_arguments(T "ALONE" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    if(T_ALONE)
      target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main np_warnings)
    else()
      target_link_libraries(${name} PRIVATE ${T_LIBS} np_test_support GTest::gtest_main np_warnings)
    endif()
    np_batch_sources(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endfunction()

  np_add_test(test_msp
    SOURCES msp/crc_test.cpp msp/decoder_test.cpp msp/encoder_test.cpp msp/messages_test.cpp
           
            msp/capture_test.cpp msp/client_test.cpp msp/transport_test.cpp msp/fc_flags_test.cpp
    LIBS np_msp np_msp_serial util)
  np_add_test(test_sim
    SOURCES sim/frames_test.cpp sim/airframe_test.cpp sim/rotors_test.cpp sim/simulator_test.cpp
            sim/noise_test.cpp sim/imu_average_test.cpp sim/vibration_test.cpp
    LIBS np_sim)
  np_add_test(test_hil
    SOURCES hil/fc/fc_steps_test.cpp hil/fc/flight_core_test.cpp hil/fc/flight_math_test.cpp
            hil/fc/inav_attitude_estimator_test.cpp hil/fc/inav_rate_loop_test.cpp
            hil/fc/throttle_effects_test.cpp
            hil/fc/biquad_lowpass_test.cpp hil/fc/stick_feedforward_test.cpp
            hil/backends/inav_setup_test.cpp hil/backends/inav_arming_test.cpp
            hil/backends/inav_units_test.cpp hil/backends/loopback_flight_test.cpp
            hil/backends/sitl_frames_test.cpp hil/backends/sitl_stamps_test.cpp
            hil/session/session_test.cpp hil/session/session_stages_test.cpp
            hil/session/estimate_agreement_test.cpp hil/blackbox/blackbox_log_test.cpp
    LIBS np_hil)
  # its own binary: it replaces the global operator new
  np_add_test(test_allocation SOURCES hil/session/allocation_test.cpp LIBS np_hil)
  np_add_test(test_neat ALONE
    SOURCES neat/activation_test.cpp neat/operators_test.cpp neat/network_test.cpp
            neat/population_test.cpp neat/genome_json_test.cpp neat/xor_test.cpp
            neat/pole_balancing_test.cpp
            neat/evolve_test.cpp
    LIBS np_neat)
  # the installed library, found by another project's find_package (a sanitizer build's
  # library needs the sanitizer runtime, which the consumer does not link)
  if(NOT NEATPILOT_SANITIZE)
    add_test(NAME NeatConsumer.BuildsAgainstTheInstalledLibrary
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/neat_consumer -DGENERATOR=${CMAKE_GENERATOR}
              -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/neat/consumer_test.cmake)
    set_tests_properties(NeatConsumer.BuildsAgainstTheInstalledLibrary PROPERTIES TIMEOUT 300)
  endif()
  np_add_test(test_fwexport SOURCES fwexport/fixed_point_test.cpp fwexport/codegen_test.cpp
            fwexport/firmware_tree_test.cpp LIBS np_fwexport)
  np_add_test(test_host
    SOURCES host/config/config_test.cpp host/config/settings_binding_test.cpp
            host/config/airframes_test.cpp host/fc/fc_address_test.cpp host/fc/fc_settings_test.cpp
            host/episode/loopback_hover_test.cpp host/episode/hover_fitness_test.cpp
            host/episode/genome_pilot_test.cpp host/tasks/tasks_test.cpp
            host/training/train_test.cpp host/training/robust_training_test.cpp
            host/training/bench_train_test.cpp host/evaluation/evaluate_test.cpp
            host/commands/cli_test.cpp host/commands/fly_test.cpp host/commands/blackbox_test.cpp host/commands/export_test.cpp
            host/commands/fc_response_test.cpp host/response/response_analysis_test.cpp
            host/response/response_recorder_test.cpp
            docs/readme_quick_start_test.cpp docs/docs_test.cpp
    LIBS np_host_lib np_msp_serial util)
  target_compile_definitions(test_host PRIVATE NEATPILOT_EXE="$<TARGET_FILE:neatpilot>"
                                               NEATPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_host neatpilot)
  np_add_test(test_report SOURCES report/report_test.cpp LIBS np_report PkgConfig::HTTPLIB)
  np_add_test(test_mpi SOURCES host/training/mpi_train_test.cpp host/training/one_node_slurm.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_mpi PRIVATE NEATPILOT_EXE="$<TARGET_FILE:neatpilot>"
                                              NEATPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              $<$<BOOL:${NEATPILOT_MPI}>:NEATPILOT_HAVE_MPI=1>)
  add_dependencies(test_mpi neatpilot)
  # the page in headless Chromium (skipped, exit 77, where there is none); it writes the README's
  # screenshots to build/<preset>/report_page/screenshots
  add_test(NAME ReportPage.InChromium
    COMMAND ${NP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report/report_page_test.cjs
            --neatpilot $<TARGET_FILE:neatpilot> --source ${PROJECT_SOURCE_DIR}
            --work ${CMAKE_BINARY_DIR}/report_page)
  set_tests_properties(ReportPage.InChromium PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

  # real firmware peers (skip unless NEATPILOT_BETAFLIGHT_SITL / NEATPILOT_INAV_SITL name the
  # binaries) and the firmware builds (NEATPILOT_BETAFLIGHT_TREE / NEATPILOT_INAV_TREE name
  # checkouts: a build from scratch takes minutes); both SITLs listen on TCP 5760/5761, so
  # their tests never run at the same time
  # a Betaflight SITL whose gyro loop never ran, for the test of neatpilot's restarts
  add_executable(fake_betaflight_sitl support/fake_betaflight_sitl.cpp)
  target_link_libraries(fake_betaflight_sitl PRIVATE np_msp np_warnings)
  add_executable(test_sitl sitl/betaflight_sitl_test.cpp sitl/inav_sitl_test.cpp
                           sitl/managed_sitl_test.cpp sitl/firmware_build_test.cpp
                           sitl/fc_response_sitl_test.cpp sitl/blackbox_sitl_test.cpp)
  target_link_libraries(test_sitl PRIVATE np_test_support np_fwexport np_hil GTest::gtest_main
                                          np_warnings)
  target_compile_definitions(test_sitl PRIVATE NEATPILOT_EXE="$<TARGET_FILE:neatpilot>"
                                               NEATPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               NEATPILOT_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/tests/testdata"
                                               FAKE_BETAFLIGHT_SITL="$<TARGET_FILE:fake_betaflight_sitl>")
  add_dependencies(test_sitl neatpilot fake_betaflight_sitl)
  np_batch_sources(test_sitl)
  gtest_discover_tests(test_sitl DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 1800 RESOURCE_LOCK sitl_tcp_ports)
endif()

if(NEATPILOT_FUZZ)
  add_executable(msp_decoder_fuzz fuzz/msp_decoder_fuzz.cpp)
  target_compile_options(msp_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(msp_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(msp_decoder_fuzz PRIVATE np_msp)
  # the library itself gets coverage instrumentation too, so the fuzzer sees the state machine
  target_compile_options(np_msp PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endif()
