// Who a process is, well enough to tell later whether it is still running:
// its pid and host, and on Linux the boot's ID, its PID namespace and its
// start time since boot, so a reused pid, a reboot or a container does not
// pass for the same process. The
// campaign lock (library.hpp) stores it.
#pragma once

#include <string>

namespace soilunit::library {

struct ProcessIdentity {
  long long pid = 0;
  std::string host;
  std::string start;  ///< "<boot id>/<pid namespace>/<start ticks>" on Linux, else ""
};

ProcessIdentity this_process();

/// True only where it can be proven: on this host, no process with that
/// pid, or one that started at another time or in another boot. A process
/// on another host, or in another PID namespace of this boot (a container
/// sharing the host name), is never provably gone.
bool provably_gone(const ProcessIdentity& p);

}  // namespace soilunit::library
