# np_msp: MSP framing, messages, client and the transports that need only the OS.
add_library(np_msp
  src/client.cpp
  src/fc_flags.cpp
  src/framing/decoder.cpp
  src/framing/encoder.cpp
  src/ids.cpp
  src/messages.cpp
  src/transport/fd_io.cpp
  src/transport/fd_transport.cpp
  src/transport/memory_transport.cpp
  src/transport/tcp_transport.cpp)
target_include_directories(np_msp PUBLIC include PRIVATE src)
target_link_libraries(np_msp PUBLIC Threads::Threads PRIVATE np_warnings)

# np_msp_serial: the serial transport, kept apart so np_msp needs nothing beyond the OS
add_library(np_msp_serial src/transport/serial_transport.cpp)
target_include_directories(np_msp_serial PRIVATE src)
target_link_libraries(np_msp_serial PUBLIC np_msp PRIVATE PkgConfig::LIBSERIALPORT np_warnings)
