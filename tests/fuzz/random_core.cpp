// Seeded random driver over the core (the cases of core_harness.hpp from a Mersenne Twister
// instead of libFuzzer): random_core [cases] [seed]. Prints the counts, exits 1 on a violation.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core_harness.hpp"

int main(int argc, char** argv) {
  const long cases = argc > 1 ? std::atol(argv[1]) : 100000;
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  // Optional third argument: write case number N's bytes to stdout-named file (to replay it
  // with the fuzz target or a debugger) and stop.
  const long dump = argc > 3 ? std::atol(argv[3]) : -1;
  std::mt19937_64 rng(seed);
  std::uint8_t buffer[1024];
  predstop::fuzz::Report report;
  long per_component[predstop::fuzz::kComponents] = {};
  const auto start = std::chrono::steady_clock::now();
  for (long c = 0; c < cases; ++c) {
    const std::size_t size = 1 + std::size_t(rng() % sizeof(buffer));
    for (std::size_t i = 0; i < size; ++i) buffer[i] = std::uint8_t(rng());
    if (c == dump) {
      std::FILE* f = std::fopen("random_core_case.bin", "wb");
      if (f != nullptr) {
        std::fwrite(buffer, 1, size, f);
        std::fclose(f);
      }
      std::printf("wrote case %ld (%zu bytes) to random_core_case.bin\n", c, size);
    }
    report.case_index = c;
    predstop::fuzz::run_case(buffer, size, report);
    ++per_component[(buffer[0] >> 1) % predstop::fuzz::kComponents];
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("random_core: %ld cases (seed %llu), %ld checks, %ld violations, %.1f s\n", cases,
              seed, report.checks, report.violations, seconds);
  for (int i = 0; i < predstop::fuzz::kComponents - 1; ++i)
    std::printf("  %-18s %ld cases\n", predstop::fuzz::kComponentNames[i],
                per_component[i] + (i == predstop::fuzz::kComponents - 2
                                        ? per_component[predstop::fuzz::kComponents - 1]
                                        : 0));
  report.print_kinds();
  return report.violations == 0 ? 0 : 1;
}
