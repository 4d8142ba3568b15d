#include "process_identity.hpp"

#include <cerrno>
#include <csignal>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace soilunit::library {
namespace {

std::string host_name() {
  char b[256] = {};
  if (::gethostname(b, sizeof b - 1) != 0) return "unknown-host";
  return b;
}

/// "<boot id>/<start ticks>" of a pid from /proc; "" where /proc cannot tell.
std::string start_of(long long pid) {
  std::ifstream boot("/proc/sys/kernel/random/boot_id");
  std::string boot_id;
  if (!(boot >> boot_id)) return "";
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return "";
  // Field 22 (starttime) counts from after the command's closing parenthesis,
  // which may itself hold spaces.
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return "";
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  for (int k = 3; k <= 22 && rest >> field; ++k)
    if (k == 22) return boot_id + "/" + field;
  return "";
}

}  // namespace

ProcessIdentity this_process() {
  ProcessIdentity p;
  p.pid = ::getpid();
  p.host = host_name();
  p.start = start_of(p.pid);
  return p;
}

bool provably_gone(const ProcessIdentity& p) {
  if (p.host != host_name()) return false;
  if (::kill(pid_t(p.pid), 0) != 0 && errno == ESRCH) return true;
  // A process with that pid runs: the same one unless its start differs.
  if (p.start.empty()) return false;
  const std::string now = start_of(p.pid);
  return !now.empty() && now != p.start;
}

}  // namespace soilunit::library
