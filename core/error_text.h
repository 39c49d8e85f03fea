// The one-line text of an exception for a user (the command line's main and the runner of
// `silo run` report failures through it).
#pragma once
#include <cerrno>
#include <exception>
#include <new>
#include <string>
#include <system_error>

namespace silo {

// The one line a user reads for an exception: its message, but for the standard library's
// resource failures, whose what() ("std::bad_alloc", "Resource temporarily unavailable") does not
// say what ran out. Every front end and the runner of units report failures through it.
inline std::string describe(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e))
    return "out of memory (the input asks for more than this machine, or its limit ulimit -v, allows)";
  if (const auto* s = dynamic_cast<const std::system_error*>(&e); s && s->code() == std::errc::resource_unavailable_try_again)
    return std::string("cannot start a thread: ") + e.what() +
           " (out of memory, or the limits on address space and processes: ulimit -v, ulimit -u)";
  return e.what();
}

}  // namespace silo
