#include "process_identity.hpp"

#include <cerrno>
#include <csignal>
#include <filesystem>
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

/// This process's PID namespace ("pid:[4026531836]"): pids name processes
/// only within one, and containers on one host each have their own.
std::string pid_namespace() {
  std::error_code error;
  const std::filesystem::path ns = std::filesystem::read_symlink("/proc/self/ns/pid", error);
  return error ? std::string("?") : ns.string();
}

/// "<boot id>/<pid namespace>/<start ticks>" of a pid from /proc; "" where
/// /proc cannot tell.
std::string start_of(long long pid) {
  std::ifstream boot("/proc/sys/kernel/random/boot_id");
  std::string boot_id;
  if (!(boot >> boot_id)) return "";
  boot_id += "/" + pid_namespace();
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return "";
  // Field 22 (starttime) counts from after the command's closing parenthesis,
  // which may itself hold spaces.
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos || close + 2 > line.size()) return "";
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
  // Another PID namespace (a container sharing the host name): its pids are
  // not ours to look up.
  const std::string mine = start_of(::getpid());
  const auto scope = [](const std::string& start) { return start.substr(0, start.rfind('/')); };
  if (!p.start.empty() && !mine.empty() && scope(p.start) != scope(mine)) {
    // Another boot of this host: gone. Another namespace in this boot: unknown.
    return p.start.substr(0, p.start.find('/')) != mine.substr(0, mine.find('/'));
  }
  if (::kill(pid_t(p.pid), 0) != 0 && errno == ESRCH) return true;
  // A process with that pid runs: the same one unless its start differs.
  if (p.start.empty()) return false;
  const std::string now = start_of(p.pid);
  return !now.empty() && now != p.start;
}

}  // namespace soilunit::library
