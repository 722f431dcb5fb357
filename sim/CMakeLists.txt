# np_sim: airframe physics; frame and unit conventions shared with every backend.
add_library(np_sim src/frames.cpp)
target_include_directories(np_sim PUBLIC include)
target_link_libraries(np_sim PUBLIC Eigen3::Eigen PRIVATE np_warnings)
