// The process's stop request, for long loops that take no Run_control or Deposition_options
// (the density maps: a million sectors took 32 s to notice a Ctrl-C). A front end that handles
// Ctrl-C registers its flag here (the command line's SIGINT flag); those loops poll it every few
// thousand steps and throw silo::Interrupted, which the runner of `silo run` reports as a stop.
#pragma once
#include <atomic>
#include <cstddef>

#include "core/error.h"

namespace silo {

// The flag polled by poll_process_stop (nullptr: none, the default).
void set_process_stop_flag(const std::atomic<bool>* flag);
bool process_stop_requested();

// Polls the flag on every 4096th step; throws Interrupted if it is set.
inline void poll_process_stop(std::size_t step) {
  if ((step & 4095) == 0 && process_stop_requested()) throw Interrupted();
}

}  // namespace silo
