#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>

#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/messages.hpp"
#include "neatpilot/msp/transport/memory_transport.hpp"
#include "neatpilot/msp/transport/serial_transport.hpp"
#include "neatpilot/msp/transport/tcp_transport.hpp"
#include "replay_fc.hpp"

namespace {

using namespace std::chrono_literals;

std::string afterPrefix(const std::string& address, const std::string& prefix) {
  return address.substr(prefix.size());
}

TEST(MemoryPipe, MovesBytesBothWays) {
  auto pipe = msp::makeMemoryPipe(16);
  const std::uint8_t a[] = {1, 2, 3};
  pipe.host->write(a);
  std::array<std::uint8_t, 8> buf{};
  ASSERT_EQ(pipe.device->read(buf, 0us), 3u);
  EXPECT_EQ(buf[2], 3);
  EXPECT_EQ(pipe.device->read(buf, 0us), 0u);
  pipe.device->write(a);
  EXPECT_EQ(pipe.host->available(), 3u);
}

TEST(MemoryPipe, FullAndClosed) {
  auto pipe = msp::makeMemoryPipe(4);
  const std::uint8_t five[] = {1, 2, 3, 4, 5};
  EXPECT_THROW(pipe.host->write(five), msp::TransportError);
  const std::uint8_t two[] = {1, 2};
  pipe.host->write(two);
  pipe.host->close();
  std::array<std::uint8_t, 8> buf{};
  EXPECT_EQ(pipe.device->read(buf, 1ms), 2u);  // what was sent before closing still arrives
  try {
    pipe.device->read(buf, 1ms);
    FAIL();
  } catch (const msp::TransportError& e) {
    EXPECT_EQ(e.kind(), msp::TransportErrorKind::Disconnected);
  }
}

TEST(Tcp, RefusedConnectionSaysSo) {
  // bind a port, then close it, so nothing listens there
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const auto port = ntohs(addr.sin_port);
  ::close(fd);
  try {
    msp::TcpTransport t("127.0.0.1", port);
    FAIL();
  } catch (const msp::TransportError& e) {
    EXPECT_EQ(e.kind(), msp::TransportErrorKind::Refused);
    EXPECT_NE(std::string(e.what()).find(std::to_string(port)), std::string::npos);
  }
}

TEST(Tcp, UnknownHost) {
  try {
    msp::TcpTransport t("no-such-host.invalid", 5761);
    FAIL();
  } catch (const msp::TransportError& e) {
    EXPECT_EQ(e.kind(), msp::TransportErrorKind::NotFound);
  }
}

TEST(Tcp, TalksToTheReplayedSitl) {
  auto server = nptest::ReplayServer::tcp();
  const auto hostport = afterPrefix(server->address(), "tcp:127.0.0.1:");
  msp::TcpTransport t("127.0.0.1", static_cast<std::uint16_t>(std::stoi(hostport)));
  msp::Client client(t);
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  EXPECT_EQ(client.get<msp::ApiVersion>().minor, 49);
}

TEST(Tcp, PeerClosingIsADisconnect) {
  auto s = nptest::ReplayServer::tcp();
  const auto port = std::stoi(afterPrefix(s->address(), "tcp:127.0.0.1:"));
  msp::TcpTransport t("127.0.0.1", static_cast<std::uint16_t>(port));
  msp::Client client(t, {100ms, 0, msp::Version::V1});
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  s.reset();  // the server goes away
  EXPECT_THROW(
      {
        for (int i = 0; i < 5; ++i) client.get<msp::FcVariant>();
      },
      msp::TransportError);
}

// an FC that rebooted: the same address, a new connection
TEST(Tcp, ReopenConnectsToTheSameAddressAgain) {
  auto server = nptest::ReplayServer::tcp();
  const auto port = std::stoi(afterPrefix(server->address(), "tcp:127.0.0.1:"));
  msp::TcpTransport t("127.0.0.1", static_cast<std::uint16_t>(port));
  msp::Client client(t, {200ms, 0, msp::Version::V1});
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  ASSERT_TRUE(t.reopen(0ms));
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  server.reset();
  EXPECT_THROW(t.reopen(0ms), msp::TransportError);
}

TEST(Tcp, AnAdoptedSocketCannotBeReopened) {
  std::array<int, 2> fds{};
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, fds.data()), 0);
  msp::TcpTransport t(fds[0], "peer");
  EXPECT_FALSE(t.reopen(0ms));
  ::close(fds[1]);
}

TEST(Serial, ReopenOpensTheSamePortAgainAndLocksIt) {
  auto server = nptest::ReplayServer::pty();
  const auto path = afterPrefix(server->address(), "serial:");
  msp::SerialTransport port(path);
  msp::Client client(port, {200ms, 0, msp::Version::V1});
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  ASSERT_TRUE(port.reopen(0ms));
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  EXPECT_THROW(msp::SerialTransport second(path), msp::TransportError);
}

TEST(Serial, TalksToTheReplayedSitlOverAPty) {
  auto server = nptest::ReplayServer::pty();
  msp::SerialTransport port(afterPrefix(server->address(), "serial:"));
  msp::Client client(port);
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  EXPECT_EQ(client.get<msp::FcVersion>().toString(), "2026.12.0-alpha");
}

TEST(Serial, MissingPortIsNotFound) {
  try {
    msp::SerialTransport port("/dev/ttyNEATPILOT-missing");
    FAIL();
  } catch (const msp::TransportError& e) {
    EXPECT_EQ(e.kind(), msp::TransportErrorKind::NotFound);
    EXPECT_NE(std::string(e.what()).find("no such port"), std::string::npos);
  }
}

TEST(Serial, SecondOpenIsBusy) {
  auto server = nptest::ReplayServer::pty();
  const auto path = afterPrefix(server->address(), "serial:");
  msp::SerialTransport first(path);
  try {
    msp::SerialTransport second(path);
    FAIL();
  } catch (const msp::TransportError& e) {
    EXPECT_EQ(e.kind(), msp::TransportErrorKind::Busy);
    EXPECT_NE(std::string(e.what()).find("busy"), std::string::npos);
  }
}

TEST(Serial, RefusesNonMspBytes) {
  auto server = nptest::ReplayServer::pty();
  msp::SerialTransport port(afterPrefix(server->address(), "serial:"));
  const std::uint8_t cli_entry[] = {'#', '\r', '\n'};
  EXPECT_THROW(port.write(cli_entry), std::logic_error);
  const std::uint8_t reboot_char[] = {'R'};
  EXPECT_THROW(port.write(reboot_char), std::logic_error);
  EXPECT_EQ(server->fc().requests_seen, 0);
}

TEST(Serial, DeviceGoingAwayIsADisconnect) {
  auto server = nptest::ReplayServer::pty();
  msp::SerialTransport port(afterPrefix(server->address(), "serial:"));
  msp::Client client(port, {100ms, 0, msp::Version::V1});
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  server.reset();  // closes the pty master, as a vanished USB device would
  EXPECT_THROW(
      {
        for (int i = 0; i < 5; ++i) client.get<msp::FcVariant>();
      },
      msp::TransportError);
}

}  // namespace
