add_subdirectory(neat)

# np_host_lib: configuration, FC addressing, the commands' logic; only host/ logs and parses CLI
add_library(np_host_lib
  lib/src/benchmarks/bench_closed_loop.cpp
  lib/src/benchmarks/bench_mpi.cpp
  lib/src/benchmarks/bench_msp.cpp
  lib/src/benchmarks/bench_neat.cpp
  lib/src/benchmarks/bench_physics.cpp
  lib/src/benchmarks/machine_info.cpp
  lib/src/config/closest_name.cpp
  lib/src/config/config.cpp
  lib/src/config/settings_table.cpp
  lib/src/config/settings_history.cpp
  lib/src/config/sim_config.cpp
  lib/src/episode/episode.cpp
  lib/src/episode/flight_log.cpp
  lib/src/episode/genome_pilot.cpp
  lib/src/episode/local_farm.cpp
  lib/src/episode/telemetry_csv.cpp
  lib/src/episode/worker_threads.cpp
  lib/src/evaluation/champion_flight.cpp
  lib/src/evaluation/evaluation.cpp
  lib/src/fc/fc_address.cpp
  lib/src/fc/fc_connection.cpp
  lib/src/fc/fc_info.cpp
  lib/src/fc/fc_settings.cpp
  lib/src/fc/inav_sitl.cpp
  lib/src/fc/managed_sitl.cpp
  lib/src/pilots/export_pilot.cpp
  lib/src/pilots/pilot_file.cpp
  lib/src/pilots/pilot_profile.cpp
  lib/src/pilots/private_directory.cpp
  lib/src/response/fc_response.cpp
  lib/src/response/response_analysis.cpp
  lib/src/response/stick_programme.cpp
  lib/src/tasks/hover_task.cpp
  lib/src/tasks/takeoff_land_task.cpp
  lib/src/tasks/task_spec.cpp
  lib/src/tasks/waypoint_task.cpp
  lib/src/training/champion_replay.cpp
  lib/src/training/checkpoint.cpp
  lib/src/training/crown.cpp
  lib/src/training/generation_record.cpp
  lib/src/training/generation_scoring.cpp
  lib/src/training/reflight.cpp
  lib/src/training/run_directory.cpp
  lib/src/training/run_lock.cpp
  lib/src/training/trainer.cpp
  lib/src/training/training_run.cpp
  lib/src/training/training_setup.cpp)
target_include_directories(np_host_lib PUBLIC lib/include)
np_batch_sources(np_host_lib)
target_link_libraries(np_host_lib
  PUBLIC np_neat np_fwexport np_sim np_hil np_msp np_msp_serial nlohmann_json::nlohmann_json spdlog::spdlog
         Threads::Threads
  PRIVATE np_warnings)

add_subdirectory(report)
if(NEATPILOT_MPI)
  add_subdirectory(mpi)
endif()

add_executable(neatpilot
  app/cli_common.cpp
  app/commands/cmd_bench.cpp
  app/commands/cmd_dump_config.cpp
  app/commands/cmd_evaluate.cpp
  app/commands/cmd_export.cpp
  app/commands/cmd_firmware.cpp
  app/commands/cmd_fly.cpp
  app/commands/cmd_report.cpp
  app/commands/cmd_serve.cpp
  app/commands/cmd_train.cpp
  app/commands/fc/cmd_fc_info.cpp
  app/commands/fc/cmd_fc_response.cpp
  app/commands/fc/cmd_ports.cpp
  app/commands/fc/cmd_vfc.cpp
  app/interrupt.cpp
  app/main.cpp
  app/pilots/pilot_choice.cpp
  app/pilots/pilot_config.cpp)
# the commands and pilot choices include the app's own headers by name
target_include_directories(neatpilot PRIVATE app)
target_link_libraries(neatpilot PRIVATE np_host_lib np_report np_fwexport Boost::program_options np_warnings)
# what --version prints: the commit the build was configured at (empty outside a git checkout)
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE NEATPILOT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set_property(SOURCE app/main.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             NEATPILOT_VERSION="${PROJECT_VERSION}" NEATPILOT_COMMIT="${NEATPILOT_COMMIT}"
             NEATPILOT_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# main.cpp alone: a new commit recompiles it, not a batch of commands
set_property(SOURCE app/main.cpp PROPERTY SKIP_UNITY_BUILD_INCLUSION ON)
np_batch_sources(neatpilot)
if(NEATPILOT_MPI)
  target_link_libraries(neatpilot PRIVATE np_host_mpi)
  target_compile_definitions(neatpilot PRIVATE NEATPILOT_HAVE_MPI=1)
endif()
set_target_properties(neatpilot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS neatpilot RUNTIME DESTINATION bin)
