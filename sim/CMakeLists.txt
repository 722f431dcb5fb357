# np_sim: airframe physics on ODE, the IMU and wind models; frame and unit conventions.
add_library(np_sim
  src/airframe/compile_airframe.cpp
  src/airframe/randomization.cpp
  src/airframe/rotors.cpp
  src/frames.cpp
  src/ode_floor.cpp
  src/ode_world.cpp
  src/rng.cpp
  src/sensors/imu_model.cpp
  src/sensors/vibration.cpp
  src/simulator.cpp
  src/wind.cpp)
target_include_directories(np_sim PUBLIC include PRIVATE src)
target_link_libraries(np_sim PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE Threads::Threads np_warnings)
