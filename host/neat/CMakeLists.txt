# np_neat: the NEAT core, a library of its own that other programs can link and install.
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
  src/xor_experiment.cpp)
target_include_directories(np_neat PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(np_neat PUBLIC nlohmann_json::nlohmann_json PRIVATE np_warnings)
install(TARGETS np_neat EXPORT neatpilot-neat ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
