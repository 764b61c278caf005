#pragma once
// main() of the command-line tools (probes, benches): runs the tool and turns an exception into
// the project's one-line error, "<tool>: <what>", with exit code 1.
#include <exception>
#include <iostream>

namespace slider::core {

template <class Fn>
int runTool(const char* tool, int argc, char** argv, Fn&& run) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace slider::core
