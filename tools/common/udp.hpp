/// @file
/// Loopback UDP for the tools: a receiving socket bound to 127.0.0.1 (netsketch-live: the
/// tracker's packets) and a sending one (VMC, a replayed track, netsketch-track --osf).
/// Loopback only: a port is all a user gives.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <string>

namespace tools {

/// An IPv4 UDP socket; closed with the object.
class UdpSocket {
 public:
  UdpSocket() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    if (fd_ < 0) throw std::runtime_error(std::string("cannot create a UDP socket: ") + std::strerror(errno));
  }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket() { ::close(fd_); }

  /// Listens on 127.0.0.1:port; `option` names the option in the error (a port in use).
  void bind_loopback(int port, const std::string& option) {
    // A deep receive buffer: a burst of packets waits for the frame loop instead of being dropped
    // by the kernel (the loop then keeps only the newest).
    const int bytes = 1 << 21;
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
    const sockaddr_in a = loopback(port);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error(option + " " + std::to_string(port) + ": cannot listen on 127.0.0.1:" +
                               std::to_string(port) + ": " + std::strerror(errno));
  }

  /// Waits up to `timeout_ms` for a datagram: its size (0 for an empty one), or -1 when none
  /// came (the time passed, or a signal interrupted the wait).
  long receive(unsigned char* buffer, std::size_t capacity, int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready < 0 && errno != EINTR)
      throw std::runtime_error(std::string("waiting for a tracker packet failed: ") + std::strerror(errno));
    return ready > 0 ? receive_now(buffer, capacity) : -1;
  }

  /// A datagram already waiting: its size (0 for an empty one; a datagram larger than
  /// `capacity` is cut, and MSG_TRUNC returns its real size, which the decoder refuses), or -1
  /// when none is.
  long receive_now(unsigned char* buffer, std::size_t capacity) {
    const ssize_t n = ::recv(fd_, buffer, capacity, MSG_DONTWAIT | MSG_TRUNC);
    if (n >= 0) return static_cast<long>(n);
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return -1;
    throw std::runtime_error(std::string("receiving a tracker packet failed: ") + std::strerror(errno));
  }

  /// Sends one datagram to 127.0.0.1:port; false when the system refused it (no receiver is not
  /// an error for UDP; a full buffer drops the datagram, as UDP may).
  bool send_to(const unsigned char* data, std::size_t size, int port) noexcept {
    const sockaddr_in a = loopback(port);
    return ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&a), sizeof a) ==
           static_cast<ssize_t>(size);
  }

 private:
  static sockaddr_in loopback(int port) noexcept {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
  }
  int fd_;
};

/// A loopback destination, "127.0.0.1:PORT" or "localhost:PORT", read whole: its port (1 to
/// 65535). Anything else (another host, no port, trailing characters) throws
/// std::invalid_argument naming `option`: nothing the tools send leaves the machine.
inline int loopback_port(const std::string& option, const std::string& text) {
  const auto colon = text.rfind(':');
  const std::string host = colon == std::string::npos ? "" : text.substr(0, colon);
  int port = 0;
  const char* first = text.data() + (colon == std::string::npos ? text.size() : colon + 1);
  const char* last = text.data() + text.size();
  const auto r = std::from_chars(first, last, port);
  if ((host != "127.0.0.1" && host != "localhost") || first == last || r.ec != std::errc() || r.ptr != last ||
      port < 1 || port > 65535)
    throw std::invalid_argument(option + ": expected 127.0.0.1:PORT or localhost:PORT (loopback only, PORT 1 to "
                                "65535), got '" + text + "'");
  return port;
}

}  // namespace tools
