// parallel.h — the one place that turns a user's thread request into an OpenMP thread count.
//
// Every parallel loop in core/ passes the result as num_threads(...) to its own region, so a
// caller (e.g. a server worker pool) that asks for 1 thread never gets nested oversubscription.
#pragma once

namespace graspd {

// requested <= 0 means "all cores" (omp_get_num_procs()); otherwise the value itself.
int resolve_thread_count(int requested);

}  // namespace graspd
