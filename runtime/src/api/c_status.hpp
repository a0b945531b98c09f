// Shared by the C API files: runs C++ code and turns its exceptions into a status code plus a
// message in the calling thread's one error string, which pushgn_last_error() returns for every
// family of calls (prediction and planning alike).
#pragma once

#include <new>
#include <string>

#include "pushgn/pushgn.h"
#include "pushgn/types.hpp"

namespace pushgn::bridge {

// The calling thread's message of its last failed C call ("" after a successful one). Defined in
// the runtime (api/c_api.cpp) and exported from libpushgn.so, the one name it exports outside the
// public headers: libpushgn_planner.so's C API writes the same string (docs/architecture.md,
// "Exports").
__attribute__((visibility("default"))) std::string& c_last_error();

}  // namespace pushgn::bridge

namespace pushgn::detail {

using bridge::c_last_error;

// Stores `message` as the thread's last error and returns `status`.
inline pushgn_status fail(pushgn_status status, const std::string& message) {
  c_last_error() = message;
  return status;
}

// Clears the thread's last error and returns PUSHGN_OK.
inline pushgn_status succeed() {
  c_last_error().clear();
  return PUSHGN_OK;
}

// Runs f(); pushgn::Error becomes `on_error`, anything else PUSHGN_ERROR_INTERNAL; success
// clears the last error.
template <class F>
pushgn_status guarded(pushgn_status on_error, F&& f) {
  try {
    f();
    return succeed();
  } catch (const pushgn::Error& e) {
    return fail(on_error, e.what());
  } catch (const std::bad_alloc&) {
    return fail(PUSHGN_ERROR_INTERNAL, "out of memory");
  } catch (const std::exception& e) {
    return fail(PUSHGN_ERROR_INTERNAL, e.what());
  }
}

}  // namespace pushgn::detail
