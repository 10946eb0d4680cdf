#include "support/lsl_scope.hpp"

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace forearm::test {

std::string use_machine_scope_lsl(const std::string& tag) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string session = tag + "-" + std::to_string(getpid());
  const std::string path =
      std::string(tmp && *tmp ? tmp : "/tmp") + "/forearm-lsl-" + session + ".cfg";
  std::ofstream f(path);
  f << "; written by a forearm test: LSL on this machine only, in a session of this test's own\n"
       "[ports]\nIPv6 = disable\n"
       "[multicast]\nResolveScope = machine\n"
       // Quicker re-resolves: with machine scope only the newest outlet answers the first query
       // fast. (liblsl reads it from [tuning]: api_config.cpp, tuning.MulticastMinRTT.)
       "[tuning]\nMulticastMinRTT = 0.05\n"
       "[lab]\nKnownPeers = {127.0.0.1}\nSessionID = "
    << session
    << "\n"
       "[log]\nlevel = -2\n";
  if (!f) throw std::runtime_error("cannot write the LSL config " + path);
  setenv("LSLAPICFG", path.c_str(), 1);
  return path;
}

std::string venv_python() { return FOREARM_VENV_PYTHON; }

}  // namespace forearm::test
