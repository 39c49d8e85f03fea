#include "core/stop.h"

namespace silo {

namespace {
std::atomic<const std::atomic<bool>*> process_flag{nullptr};
}

void set_process_stop_flag(const std::atomic<bool>* flag) { process_flag.store(flag); }

bool process_stop_requested() {
  const std::atomic<bool>* flag = process_flag.load(std::memory_order_relaxed);
  return flag && flag->load(std::memory_order_relaxed);
}

}  // namespace silo
