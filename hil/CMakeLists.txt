# np_hil: the virtual FC, FC backends and the session loop; each backend owns its firmware units.
add_library(np_hil
  src/attitude_estimator.cpp
  src/baseline_pilot.cpp
  src/betaflight_sitl_backend.cpp
  src/fc_config.cpp
  src/flight_core.cpp
  src/flight_math.cpp
  src/inav_hitl_backend.cpp
  src/inav_setup.cpp
  src/biquad_lowpass.cpp
  src/inav_units.cpp
  src/loopback_backend.cpp
  src/loopback_link.cpp
  src/pilot_inputs.cpp
  src/estimate_agreement.cpp
  src/session.cpp
  src/task.cpp
  src/sitl_stamps.cpp
  src/virtual_fc.cpp)
target_include_directories(np_hil PUBLIC include)
target_link_libraries(np_hil PUBLIC np_msp np_sim PRIVATE np_warnings)
