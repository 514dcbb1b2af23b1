// The benchmarks' main(): runs one, and turns an exception into one line on stderr and exit status 1.
#pragma once

#include <exception>
#include <iostream>

namespace glserve {

template <typename Run>
int benchMain(const char* name, Run&& run, int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << name << ": " << e.what() << "\n";
        return 1;
    }
}

}  // namespace glserve
