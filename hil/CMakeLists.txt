# np_hil: the virtual FC, FC backends and the session loop; each backend owns its firmware units.
add_library(np_hil
  src/backends/betaflight_sitl_backend.cpp
  src/blackbox/blackbox_encoding.cpp
  src/blackbox/blackbox_log.cpp
  src/blackbox/blackbox_recorder.cpp
  src/backends/inav_hitl_backend.cpp
  src/backends/inav_setup.cpp
  src/backends/inav_units.cpp
  src/backends/loopback_backend.cpp
  src/backends/loopback_link.cpp
  src/backends/sitl_stamps.cpp
  src/fc/attitude_estimator.cpp
  src/fc/inav_attitude_estimator.cpp
  src/fc/biquad_lowpass.cpp
  src/fc/fc_config.cpp
  src/fc/flight_core.cpp
  src/fc/stick_feedforward.cpp
  src/fc/inav_rate_loop.cpp
  src/fc/throttle_effects.cpp
  src/fc/flight_math.cpp
  src/fc/virtual_fc.cpp
  src/fc/virtual_fc_hitl.cpp
  src/fc/virtual_fc_identity.cpp
  src/fc/virtual_fc_io.cpp
  src/fc/virtual_fc_settings.cpp
  src/fc/virtual_fc_status.cpp
  src/pilots/baseline_pilot.cpp
  src/pilots/pilot_inputs.cpp
  src/session/estimate_agreement.cpp
  src/session/session.cpp
  src/session/session_stages.cpp
  src/session/task.cpp)
target_include_directories(np_hil PUBLIC include)
target_link_libraries(np_hil PUBLIC np_msp np_sim PRIVATE np_warnings)
