# np_msp: MSP framing, messages, client and the transports that need only the OS.
add_library(np_msp
  src/client.cpp
  src/decoder.cpp
  src/encoder.cpp
  src/fd_io.cpp
  src/fd_transport.cpp
  src/fc_flags.cpp
  src/ids.cpp
  src/memory_transport.cpp
  src/messages.cpp
  src/tcp_transport.cpp)
target_include_directories(np_msp PUBLIC include PRIVATE src)
target_link_libraries(np_msp PUBLIC Threads::Threads PRIVATE np_warnings)

# np_msp_serial: the serial transport, kept apart so np_msp needs nothing beyond the OS
add_library(np_msp_serial src/serial_transport.cpp)
target_include_directories(np_msp_serial PRIVATE src)
target_link_libraries(np_msp_serial PUBLIC np_msp PRIVATE PkgConfig::LIBSERIALPORT np_warnings)
