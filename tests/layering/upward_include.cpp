// upward_include.cpp — an include of the daemon, built on demand by three ctests: as a core
// file, with the core layer's include root only (build_refuses_upward_include: it must not
// compile), as a file of the experiment layer below the daemon
// (build_refuses_daemon_include_in_experiment: nor there), and as a server file
// (build_allows_downward_include: it must), so that the refusal is the layering's and not a
// broken file's.
#include "server/daemon/config.h"

int graspd_layering_probe() {
  return 0;
}
