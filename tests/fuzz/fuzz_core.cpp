// libFuzzer target over the core (the cases of core_harness.hpp): a violated invariant aborts,
// so libFuzzer records the input as a crash. Built with -DPREDSTOP_BUILD_FUZZ=ON and clang.
#include <cstdint>
#include <cstdlib>

#include "core_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  predstop::fuzz::Report report;
  predstop::fuzz::run_case(data, size, report);
  if (report.violations != 0) std::abort();
  return 0;
}
