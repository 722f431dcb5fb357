# np_neat: the NEAT core, a library of its own that other programs can link and install
# (cmake --install BUILD --component neat; then find_package(neatpilot_neat), see examples/).
add_library(np_neat
  src/activation.cpp
  src/evolve.cpp
  src/genome.cpp
  src/genome_json.cpp
  src/innovation.cpp
  src/network.cpp
  src/operators.cpp
  src/params.cpp
  src/population.cpp
  src/pole_balancing.cpp
  src/xor_experiment.cpp)
target_include_directories(np_neat PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# the project's warning flags are for building it, not for those who link it
target_link_libraries(np_neat PUBLIC nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:np_warnings>)
set_target_properties(np_neat PROPERTIES EXPORT_NAME np_neat)
install(TARGETS np_neat EXPORT neatpilot-neat ARCHIVE DESTINATION lib COMPONENT neat)
install(DIRECTORY include/neatpilot/neat DESTINATION include/neatpilot COMPONENT neat)
install(EXPORT neatpilot-neat NAMESPACE neatpilot:: FILE neatpilot_neatTargets.cmake
  DESTINATION lib/cmake/neatpilot_neat COMPONENT neat)
install(FILES cmake/neatpilot_neatConfig.cmake DESTINATION lib/cmake/neatpilot_neat
  COMPONENT neat)
