# find_package(neatpilot_neat) for programs built against the installed NEAT core:
# it brings the target neatpilot::np_neat and the JSON library its headers use.
include(CMakeFindDependencyMacro)
find_dependency(nlohmann_json)
include("${CMAKE_CURRENT_LIST_DIR}/neatpilot_neatTargets.cmake")
