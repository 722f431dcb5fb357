# np_fwexport: genome -> fixed-point C; depends on the NEAT core only.
add_library(np_fwexport src/fixed_point.cpp)
target_include_directories(np_fwexport PUBLIC include)
target_link_libraries(np_fwexport PUBLIC np_neat PRIVATE np_warnings)
