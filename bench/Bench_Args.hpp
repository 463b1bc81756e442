#pragma once
/// \file Bench_Args.hpp
/// Command lines of the benchmark programs: `PROGRAM MODE [--key value]...`.
#include <cstdio>
#include <functional>
#include <string>

namespace catena::bench {

/// Hands each `--key value` pair after the mode to `set`, which returns false
/// for a key it does not know. Prints `usage` (with argv[0]) and returns false
/// on a missing value or an unknown key.
inline bool parseOptions(int argc, char** argv, const char* usage,
                         const std::function<bool(const std::string&, const std::string&)>& set)
{
  for (int i = 2; i < argc; i += 2) {
    if (i + 1 >= argc) {
      std::fprintf(stderr, usage, argv[0]);
      return false;
    }
    if (!set(argv[i], argv[i + 1])) {
      std::fprintf(stderr, "unknown option '%s'\n", argv[i]);
      std::fprintf(stderr, usage, argv[0]);
      return false;
    }
  }
  return true;
}

}  // namespace catena::bench
