// The gettid cache of libs/dds/src/tid_cache.cpp (why: see there).
#pragma once

namespace visform::dds {

// True when libfastrtps's syscall(SYS_gettid) calls are served from the
// per-thread cache (the interposer is bound and VISFORM_TID_CACHE is not 0).
bool tidCacheActive();

}  // namespace visform::dds
