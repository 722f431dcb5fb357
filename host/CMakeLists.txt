add_subdirectory(neat)

# np_host_lib: configuration, FC addressing, the commands' logic; only host/ logs and parses CLI
add_library(np_host_lib
  lib/src/bench_closed_loop.cpp
  lib/src/bench_msp.cpp
  lib/src/bench_neat.cpp
  lib/src/bench_mpi.cpp
  lib/src/config.cpp
  lib/src/fc_address.cpp
  lib/src/fc_connection.cpp
  lib/src/fc_info.cpp
  lib/src/inav_sitl.cpp
  lib/src/machine_info.cpp
  lib/src/settings_binding.cpp
  lib/src/settings_table.cpp
  lib/src/sim_config.cpp
  lib/src/telemetry_csv.cpp
  lib/src/episode.cpp
  lib/src/evaluation.cpp
  lib/src/generation_scoring.cpp
  lib/src/episode_runner.cpp
  lib/src/evaluator_pool.cpp
  lib/src/episode_farm.cpp
  lib/src/reflight.cpp
  lib/src/export_pilot.cpp
  lib/src/private_directory.cpp
  lib/src/genome_pilot.cpp
  lib/src/tasks/hover_task.cpp
  lib/src/tasks/takeoff_land_task.cpp
  lib/src/tasks/task_spec.cpp
  lib/src/tasks/waypoint_task.cpp
  lib/src/pilot_file.cpp
  lib/src/pilot_profile.cpp
  lib/src/closest_name.cpp
  lib/src/managed_sitl.cpp
  lib/src/trainer.cpp
  lib/src/run_directory.cpp
  lib/src/run_lock.cpp
  lib/src/training_setup.cpp
  lib/src/bench_physics.cpp
  lib/src/champion_flight.cpp)
target_include_directories(np_host_lib PUBLIC lib/include)
target_link_libraries(np_host_lib
  PUBLIC np_neat np_fwexport np_sim np_hil np_msp np_msp_serial nlohmann_json::nlohmann_json spdlog::spdlog
         Threads::Threads
  PRIVATE np_warnings)

add_subdirectory(report)
if(NEATPILOT_MPI)
  add_subdirectory(mpi)
endif()

add_executable(neatpilot
  app/main.cpp
  app/cli_common.cpp
  app/cmd_bench.cpp
  app/cmd_dump_config.cpp
  app/cmd_fc_info.cpp
  app/cmd_export.cpp
  app/cmd_firmware.cpp
  app/cmd_evaluate.cpp
  app/cmd_fly.cpp
  app/pilot_choice.cpp
  app/pilot_config.cpp
  app/cmd_train.cpp
  app/cmd_vfc.cpp
  app/interrupt.cpp
  app/cmd_ports.cpp
  app/cmd_report.cpp
  app/cmd_serve.cpp)
target_link_libraries(neatpilot PRIVATE np_host_lib np_report np_fwexport Boost::program_options np_warnings)
# what --version prints: the commit the build was configured at (empty outside a git checkout)
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE NEATPILOT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_property(SOURCE app/main.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             NEATPILOT_VERSION="${PROJECT_VERSION}" NEATPILOT_COMMIT="${NEATPILOT_COMMIT}"
             NEATPILOT_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
if(NEATPILOT_MPI)
  target_link_libraries(neatpilot PRIVATE np_host_mpi)
  target_compile_definitions(neatpilot PRIVATE NEATPILOT_HAVE_MPI=1)
endif()
set_target_properties(neatpilot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS neatpilot RUNTIME DESTINATION bin)
