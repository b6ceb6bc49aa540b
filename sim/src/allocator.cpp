// sim/src/allocator.cpp: glibc malloc tuning for many short-lived Worlds (see sim/allocator.h).
#include "sim/allocator.h"

#include <cstdlib>  // defines __GLIBC__ (through <features.h>) for the test below

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace sim {

void configureAllocator()
{
#if defined(__GLIBC__)
    // Setting either threshold also turns off glibc's dynamic mmap threshold, so the values stay fixed.
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
}

}  // namespace sim
