// parallel.cpp — thread-count resolution for OpenMP regions.
#include "core/common/parallel.h"

#include <omp.h>

namespace graspd {

int resolve_thread_count(int requested) {
  if (requested > 0) return requested;
  const int procs = omp_get_num_procs();
  return procs > 0 ? procs : 1;
}

}  // namespace graspd
