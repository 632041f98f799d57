#pragma once
// An LCM provider and channel prefix of the test's own: tests running side by side share
// the loopback multicast group, not a port or channels.

#include <unistd.h>

#include <atomic>
#include <sstream>
#include <string>

namespace librarian::testing {

/// A multicast port of this test process, on the loopback group: other tests' traffic (a
/// twin's stereo pairs) does not crowd its sockets.
inline std::string test_provider() {
  std::ostringstream url;
  url << "udpm://239.255.76.67:" << 7700 + ::getpid() % 250 << "?ttl=0&recv_buf_size=4194304";
  return url.str();
}

/// A prefix no other test process uses at the same time.
inline std::string unique_channel_prefix() {
  static std::atomic<int> count{0};
  std::ostringstream prefix;
  prefix << 'T' << ::getpid() << '_' << count++ << '_';
  return prefix.str();
}

}  // namespace librarian::testing
