#pragma once
/// \file firmware.hpp
/// What startup.cpp and firmware.cpp share: the heap-call counter with its lock.

namespace firmware {

/// Counts one heap call (malloc, calloc, realloc and their _r forms); after heap_lock()
/// it prints a trap message and ends the program with a failure.
void note_heap_call();
/// From now on any heap call is a failure (the end of set-up).
void heap_lock();

}  // namespace firmware
