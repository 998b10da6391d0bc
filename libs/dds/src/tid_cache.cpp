// A per-thread cache for syscall(SYS_gettid), interposed on libc's syscall().
//
// Why: Debian 12's libfastrtps 2.9.1 is built without NDEBUG, so the asserts
// of WriterProxy (`get_mutex_owner() == get_thread_id()`) run, and each calls
// syscall(SYS_gettid): about five times per received sample, heartbeat and
// fragment. In a big swarm these are more syscalls than all the others
// together, and a syscall is expensive on a virtual machine. A thread's id
// never changes, so the answer is cached; every other call is forwarded.
//
// The executable defines `syscall` and libfastrtps.so references it, so the
// dynamic linker binds libfastrtps's calls here (the executable comes first
// in the lookup scope). tidCacheActive() is referenced by ParticipantCore so
// this object is always linked in. VISFORM_TID_CACHE=0 turns the cache off
// (for measuring it).
#include "visform/dds/tid_cache.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>
#include <cstdlib>
#include <cstring>

namespace {

using SyscallFn = long (*)(long, ...);

thread_local long cached_tid = 0;

SyscallFn realSyscall() {
  static std::atomic<SyscallFn> fn{nullptr};
  SyscallFn f = fn.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
    fn.store(f, std::memory_order_release);
  }
  return f;
}

bool enabled() {
  static const bool on = [] {
    const char* v = std::getenv("VISFORM_TID_CACHE");
    // After fork() the child's one thread has a new id: forget the parent's.
    pthread_atfork(nullptr, nullptr, [] { cached_tid = 0; });
    return v == nullptr || std::strcmp(v, "0") != 0;
  }();
  return on;
}

}  // namespace

extern "C" long syscall(long number, ...) noexcept {
  // Forward all six argument registers, as libc's syscall() reads them.
  va_list ap;
  va_start(ap, number);
  long a[6];
  for (long& x : a) x = va_arg(ap, long);
  va_end(ap);
  if (number == SYS_gettid && enabled()) {
    if (cached_tid == 0) cached_tid = realSyscall()(SYS_gettid);
    return cached_tid;
  }
  return realSyscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace visform::dds {

bool tidCacheActive() { return enabled() && dlsym(RTLD_DEFAULT, "syscall") == reinterpret_cast<void*>(&::syscall); }

}  // namespace visform::dds
