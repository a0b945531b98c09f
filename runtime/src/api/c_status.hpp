// Shared by the C API files: runs C++ code and turns its exceptions into a status code plus a
// message kept in the caller's thread-local error string (each API family has its own).
#pragma once

#include <new>
#include <string>

#include "pushgn/pushgn.h"
#include "pushgn/types.hpp"

namespace pushgn::detail {

// Stores `message` in `last_error` and returns `status`.
inline pushgn_status fail(std::string& last_error, pushgn_status status, const std::string& message) {
  last_error = message;
  return status;
}

// Runs f(); pushgn::Error becomes `on_error`, anything else PUSHGN_ERROR_INTERNAL; success
// clears `last_error`.
template <class F>
pushgn_status guarded(std::string& last_error, pushgn_status on_error, F&& f) {
  try {
    f();
    last_error.clear();
    return PUSHGN_OK;
  } catch (const pushgn::Error& e) {
    return fail(last_error, on_error, e.what());
  } catch (const std::bad_alloc&) {
    return fail(last_error, PUSHGN_ERROR_INTERNAL, "out of memory");
  } catch (const std::exception& e) {
    return fail(last_error, PUSHGN_ERROR_INTERNAL, e.what());
  }
}

}  // namespace pushgn::detail
