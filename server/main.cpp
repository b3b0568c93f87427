// main.cpp — the graspd binary: the offline commands (describe, normals, capture, sweep, merge,
// experiment) and the experiment server (`graspd serve`); commands/graspd_cli.cpp parses the
// command line.
//
// Exit codes: 0 success; 1 the command failed (its error on stderr); 2 usage error (an unknown
// or missing command prints the list of commands).
#include "server/commands/commands.h"
#include "server/commands/malloc_huge_pages.h"

int main(int argc, char** argv) {
  graspd::commands::use_malloc_huge_pages_when_serving(argc, argv);  // may restart the process
  return graspd::commands::run_graspd(argc, argv);
}
