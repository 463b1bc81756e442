#pragma once
/// \file Bench_Csv.hpp
/// CSV output of the benchmark programs: files are appended to, so one
/// command line per configuration can fill one file; the header is written
/// when the file is new.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace catena::bench {

inline FILE* openCsv(const std::string& path, const char* header)
{
  FILE* f = std::fopen(path.c_str(), "a");
  if (!f) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::exit(1);
  }
  if (std::ftell(f) == 0) std::fprintf(f, "%s\n", header);
  return f;
}

}  // namespace catena::bench
