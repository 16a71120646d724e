#include "cairn/components/socket_buffers.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPTransportDescriptor.h>
#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "cairn/components/log.h"
#include "cairn/dds/participant.h"

namespace cairn::components {

std::uint64_t kernelSocketBufferMax(const std::string& sysctl) {
  std::string path = "/proc/sys/" + sysctl;
  for (char& c : path) {
    if (c == '.') c = '/';
  }
  std::ifstream in(path);
  std::uint64_t value = 0;
  if (!(in >> value)) return 0;
  return value;
}

std::vector<SocketBufferCap> socketBufferCaps(const dds::Participant& participant) {
  std::vector<SocketBufferCap> caps;
  const std::uint64_t rmem = kernelSocketBufferMax("net.core.rmem_max");
  const std::uint64_t wmem = kernelSocketBufferMax("net.core.wmem_max");
  const auto& transports = participant.get()->get_qos().transport().user_transports;
  for (const auto& t : transports) {
    const auto* udp =
        dynamic_cast<const eprosima::fastdds::rtps::UDPTransportDescriptor*>(t.get());
    if (!udp) continue;
    auto check = [&](const char* buffer, const char* sysctl, std::uint64_t requested,
                     std::uint64_t max) {
      if (max == 0 || requested <= max) return;
      for (const SocketBufferCap& c : caps) {
        if (c.buffer == buffer && c.requested == requested) return;  // one line per size
      }
      caps.push_back({buffer, sysctl, requested, max});
    };
    check("receive", "net.core.rmem_max", udp->receiveBufferSize, rmem);
    check("send", "net.core.wmem_max", udp->sendBufferSize, wmem);
  }
  return caps;
}

void logSocketBufferCaps(const Logger& log, const dds::Participant& participant) {
  for (const SocketBufferCap& c : socketBufferCaps(participant)) {
    log.warn("socket_buffer_capped",
             {{"buffer", c.buffer},
              {"requested_bytes", c.requested},
              {"kernel_max_bytes", c.kernel_max},
              {"hint", "the kernel caps UDP " + c.buffer + " buffers at " + c.sysctl + " = " +
                           std::to_string(c.kernel_max) + " bytes; camera clouds over UDP may be "
                           "lost: sysctl -w " + c.sysctl + "=" + std::to_string(c.requested) +
                           " (docs/dds.md, Participants and transports)"}});
  }
}

namespace {

// Inodes of this process's sockets.
std::set<std::uint64_t> ownSocketInodes() {
  std::set<std::uint64_t> inodes;
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) return inodes;
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    char target[64];
    const std::string link = std::string("/proc/self/fd/") + e->d_name;
    const ssize_t n = readlink(link.c_str(), target, sizeof(target) - 1);
    if (n <= 0) continue;
    target[n] = '\0';
    unsigned long long inode = 0;
    if (std::sscanf(target, "socket:[%llu]", &inode) == 1) inodes.insert(inode);
  }
  closedir(dir);
  return inodes;
}

// Sum of the drops of `inodes` in a /proc/net/udp-style table (the inode is the 10th column,
// the drops the last).
std::uint64_t dropsIn(const char* table, const std::set<std::uint64_t>& inodes) {
  std::ifstream in(table);
  std::string line;
  std::getline(in, line);  // header
  std::uint64_t drops = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string field;
    std::vector<std::string> fields;
    while (row >> field) fields.push_back(field);
    if (fields.size() < 13) continue;
    const std::uint64_t inode = std::strtoull(fields[9].c_str(), nullptr, 10);
    if (inodes.count(inode)) drops += std::strtoull(fields.back().c_str(), nullptr, 10);
  }
  return drops;
}

}  // namespace

std::uint64_t udpDropsOfThisProcess() {
  const std::set<std::uint64_t> inodes = ownSocketInodes();
  if (inodes.empty()) return 0;
  return dropsIn("/proc/net/udp", inodes) + dropsIn("/proc/net/udp6", inodes);
}

}  // namespace cairn::components
