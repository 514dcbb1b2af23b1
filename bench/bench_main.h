// The benchmarks' main(): the server's heap settings, then runs one, and turns an exception into one line on stderr and exit status 1.
#pragma once

#include <exception>
#include <iostream>

#include "renderer/heap_tuning.h"

namespace glserve {

template <typename Run>
int benchMain(const char* name, Run&& run, int argc, char** argv) {
    keepFreedHeapMemory();  // what the server does: a large draw's time must not depend on the heap's history
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << name << ": " << e.what() << "\n";
        return 1;
    }
}

}  // namespace glserve
