// Negative control of the soft-double check in analyze.py: double arithmetic and a double libm
// call, kept in the image (-u predstop_double_control) but called by nothing. The check must
// find __aeabi_d* helpers and sin() reachable from this function — proof that it can fail —
// and none of them reachable from the core calls.
#include <cmath>

extern "C" __attribute__((noinline)) double predstop_double_control(double x) {
  return std::sin(x) * x + 1.0 / x;
}
