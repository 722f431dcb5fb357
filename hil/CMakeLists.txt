# np_hil: the virtual FC, FC backends and the session loop; each backend owns its firmware units.
add_library(np_hil
  src/attitude_estimator.cpp
  src/fc_config.cpp
  src/flight_core.cpp
  src/flight_math.cpp
  src/inav_units.cpp)
target_include_directories(np_hil PUBLIC include)
target_link_libraries(np_hil PUBLIC np_msp np_sim PRIVATE np_warnings)
