// Prints every key path of summary.json's schema (idl/summary.proto), one a line, as
// supervisor::summary_key_paths() gives them: what summary_keys_test.py checks the scripts against.
#include <cstdio>

#include "supervisor/run_summary.h"

int main() {
  for (const std::string& path : armloop::supervisor::summary_key_paths()) {
    std::printf("%s\n", path.c_str());
  }
  return 0;
}
