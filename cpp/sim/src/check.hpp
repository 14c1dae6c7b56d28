#pragma once
// Configure-time field checks shared by the simulation's validate() functions. Each throws
// ConfigError with field "<prefix>.<field>" and reason "<rule> [unit]".
#include <cmath>
#include <string>

#include "predstop/sim/errors.hpp"

namespace predstop::sim::check {

[[noreturn]] inline void fail(const std::string& prefix, const char* field,
                              const std::string& rule) {
  throw ConfigError(prefix + "." + field, rule);
}

inline void positive(double x, const std::string& prefix, const char* field, const char* unit) {
  if (!(std::isfinite(x) && x > 0.0))
    fail(prefix, field, std::string("must be finite and > 0 [") + unit + "]");
}

inline void non_negative(double x, const std::string& prefix, const char* field,
                         const char* unit) {
  if (!(std::isfinite(x) && x >= 0.0))
    fail(prefix, field, std::string("must be finite and >= 0 [") + unit + "]");
}

inline void finite(double x, const std::string& prefix, const char* field, const char* unit) {
  if (!std::isfinite(x)) fail(prefix, field, std::string("must be finite [") + unit + "]");
}

}  // namespace predstop::sim::check
