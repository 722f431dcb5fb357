# np_hil: FC backends and the session loop; each backend owns its firmware-unit conversion.
add_library(np_hil src/inav_units.cpp)
target_include_directories(np_hil PUBLIC include)
target_link_libraries(np_hil PUBLIC np_msp np_sim PRIVATE np_warnings)
