#pragma once
// The bench protocol of the C++ benchmarks (bench/README.md): each executable is a list of
// named cases, and bench/interleave.py runs one case per fresh process.
//   bench_x --list        one line per case: "<id> <description>"
//   bench_x --case <id>   that case alone: "ROW <id> <seconds>"
//   bench_x               every case in turn, a ROW line each with its description
// A case builds its own inputs (so running one case alone pays for no other's set-up)
// and returns seconds per unit of work: per batch, per call, per row, per fit or per run,
// as its description says.
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace pi2kcca::bench {

struct Case {
  std::string id;
  std::string description;
  std::function<double()> seconds;
};

inline void print_row(const Case& c, double seconds, bool describe) {
  if (describe)
    std::printf("ROW %s %.6e  # %s\n", c.id.c_str(), seconds, c.description.c_str());
  else
    std::printf("ROW %s %.6e\n", c.id.c_str(), seconds);
  std::fflush(stdout);
}

/// The executable's main: exit 0, 1 when a case threw, 2 for bad arguments.
inline int run_cases(int argc, char** argv, const std::vector<Case>& cases) {
  const auto usage = [&] {
    std::fprintf(stderr, "usage: %s [--list | --case <id>]\n", argv[0]);
    return 2;
  };
  try {
    if (argc == 1) {
      for (const Case& c : cases) print_row(c, c.seconds(), true);
      return 0;
    }
    if (argc == 2 && std::strcmp(argv[1], "--list") == 0) {
      for (const Case& c : cases) std::printf("%s %s\n", c.id.c_str(), c.description.c_str());
      return 0;
    }
    if (argc == 3 && std::strcmp(argv[1], "--case") == 0) {
      for (const Case& c : cases)
        if (c.id == argv[2]) {
          print_row(c, c.seconds(), false);
          return 0;
        }
      std::fprintf(stderr, "%s: no case named '%s' (see --list)\n", argv[0], argv[2]);
      return 2;
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", argv[0], error.what());
    return 1;
  }
  return usage();
}

}  // namespace pi2kcca::bench
