#pragma once
/// @file
/// What the kernel gives a participant's UDP sockets: the transport profiles ask for receive and
/// send buffers sized for camera clouds (config/cairn_qos.xml), and Linux silently caps a
/// request at net.core.rmem_max / net.core.wmem_max. A capped receive buffer is where
/// best-effort clouds get lost (the kernel drops the datagrams of a burst that does not fit),
/// so the components check at start and warn (`socket_buffer_capped`, with the sysctl to set).

#include <cstdint>
#include <string>
#include <vector>

namespace cairn::dds {
class Participant;
}  // namespace cairn::dds

namespace cairn::components {

class Logger;

/// One UDP socket buffer the kernel caps below what a transport asks for.
struct SocketBufferCap {
  std::string buffer;            ///< "receive" or "send"
  std::string sysctl;            ///< "net.core.rmem_max" or "net.core.wmem_max"
  std::uint64_t requested = 0;   ///< bytes the transport descriptor asks for
  std::uint64_t kernel_max = 0;  ///< the sysctl's value, bytes
};

/// The kernel's caps (bytes) from /proc/sys/net/core/{rmem,wmem}_max; 0 when unreadable.
std::uint64_t kernelSocketBufferMax(const std::string& sysctl);

/// The buffers of `participant`'s UDP transports that the kernel caps (none when every request
/// fits, the participant has no UDP transport of its own or the caps cannot be read).
std::vector<SocketBufferCap> socketBufferCaps(const dds::Participant& participant);

/// Logs each cap as a warning `socket_buffer_capped` naming the sysctl to raise.
void logSocketBufferCaps(const Logger& log, const dds::Participant& participant);

/// Datagrams the kernel dropped on this process's UDP sockets so far (the `drops` column of
/// /proc/net/udp and udp6 for the sockets among /proc/self/fd): receive-buffer overflows, the
/// loss of a best-effort cloud's fragments. 0 where /proc is not available.
std::uint64_t udpDropsOfThisProcess();

}  // namespace cairn::components
