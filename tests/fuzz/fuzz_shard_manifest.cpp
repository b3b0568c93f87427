// fuzz_shard_manifest.cpp — libFuzzer target: a shard manifest as `graspd merge` reads one
// (the bytes come from another machine). parse_shard_manifest may only throw
// std::runtime_error; a manifest it accepts holds a shard of its count, the attempts that shard
// holds of a total within the bound, and a records file that is a plain name.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "fuzz_support.h"

#include "server/experiment/shard_manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const graspd::ShardManifest m = graspd::parse_shard_manifest(text, "fuzz.shard.json");
    if (m.shard.count == 0 || m.shard.index >= m.shard.count)
      graspd::fuzz::fail("a shard outside its count");
    if (m.attempts_total > graspd::kMaxShardAttempts) graspd::fuzz::fail("a total over the bound");
    if (m.attempts != m.shard.attempts_of(m.attempts_total))
      graspd::fuzz::fail("attempts not the shard's share");
    const std::string& name = m.records_file;
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
        name.find('\0') != std::string::npos)
      graspd::fuzz::fail("a records file that is not a plain name");
  } catch (const std::runtime_error&) {  // the documented answer to a bad manifest
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a runtime_error: %s\n", e.what());
    std::abort();
  }
  return 0;
}
