#pragma once
// One named conformance check: `body` returns "" when the promise holds, else what
// was wrong; an exception is a failure that carries its message.
#include <exception>
#include <string>

#include "ho2/conformance.hpp"

namespace ho2::detail {

template <class F>
ConformanceCheck run_check(const std::string& name, F&& body) {
  ConformanceCheck check{name, false, {}};
  try {
    check.detail = body();
    check.passed = check.detail.empty();
    if (check.passed) check.detail = "ok";
  } catch (const std::exception& e) {
    check.detail = std::string("threw: ") + e.what();
  }
  return check;
}

}  // namespace ho2::detail
