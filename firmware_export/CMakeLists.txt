# np_fwexport: genome -> fixed-point C; depends on the NEAT core only.
add_library(np_fwexport src/fixed_point.cpp src/codegen.cpp src/export_spec.cpp src/host_build.cpp
                        src/verify.cpp src/target_files.cpp src/run_program.cpp
                        src/source_digest.cpp src/firmware_glue.cpp src/firmware_tree.cpp src/text_file.cpp)
target_include_directories(np_fwexport PUBLIC include)
target_link_libraries(np_fwexport PUBLIC np_neat PRIVATE np_warnings OpenSSL::Crypto ${CMAKE_DL_LIBS})
