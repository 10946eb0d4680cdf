#pragma once
// Keeps a test's LSL traffic on this machine and away from every other test's: writes a liblsl
// config file (ResolveScope = machine, KnownPeers = {127.0.0.1}, IPv6 off, a SessionID of the
// test's own) and points LSLAPICFG at it, so the test process and every process it starts
// (they inherit the environment) only ever see the streams of this test.
//
// Call it before the first liblsl call of the process: liblsl reads its config once.

#include <string>

namespace forearm::test {

// Returns the config file's path; the SessionID is `tag` plus this process id.
std::string use_machine_scope_lsl(const std::string& tag);

// The project venv's python (pylsl, pyxdf), for tests that use an independent reader.
std::string venv_python();

}  // namespace forearm::test
