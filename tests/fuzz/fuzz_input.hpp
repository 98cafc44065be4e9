#pragma once
// What the fuzz targets of the readers share (docs/fuzzing.md): the entry point libFuzzer calls,
// the input as text or as a file, and how a target reports a broken promise of a reader.
//
// A target calls a reader as the program does and catches exactly the errors the reader
// documents; any other exception escapes and ends the process (std::terminate), which libFuzzer
// and the corpus replay (replay_main.cpp) report as a crash, as they do a broken promise (fail).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

#include "temporary_directory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace grt::fuzz {

inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Ends the process with a message: a reader did not keep a documented promise.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz target: %s\n", what.c_str());
  std::abort();
}

/// This process's directory for the files a target reads, removed at exit.
inline const test::TemporaryDirectory& scratch() {
  static const test::TemporaryDirectory directory;
  return directory;
}

/// The input as the file `name` of scratch(), replacing the previous input; returns its path.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string path = scratch().file(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  if (!out.flush()) fail("cannot write the input to " + path);
  return path;
}

}  // namespace grt::fuzz
