#include "silt/app/thread_policy.h"

#include <unistd.h>

#include <cstdlib>

namespace silt {

void preferShortSpinning(char** argv) {
  if (std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY")) return;
  if (setenv("GOMP_SPINCOUNT", kSpinCount, 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: no /proc (not Linux). Go on with the defaults.
  unsetenv("GOMP_SPINCOUNT");
}

}  // namespace silt
