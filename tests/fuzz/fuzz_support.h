// Shared by the libFuzzer targets (tests/fuzz, docs/reliability.md). The io readers take a path:
// the input is written to one file per process under $TMPDIR (use a tmpfs), rewritten for every
// execution, and the reader runs on it unchanged, so the code fuzzed is exactly the code the tool
// runs (ReadFileToString included).
//
// The contract checked: a reader either returns a value that passes the target's invariants or
// throws io::IoError. Any other exception (a YAML::Exception, std::out_of_range, cv::Exception
// leaking out) would reach the CLI as an "internal error" (exit 1) and is reported as a crash
// here, as are ASan/UBSan findings, leaks and timeouts.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "handeye/geometry/pose.h"
#include "handeye/io/error.h"

namespace handeye::fuzz {

// Path of this process's input file with the given file name (the readers dispatch on names:
// camera.xml vs .yaml).
inline std::string InputPath(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  static const std::string dir = [&] {
    std::string d = std::string(tmp && *tmp ? tmp : "/tmp") + "/handeye-fuzz-" + std::to_string(getpid());
    std::string cmd = "mkdir -p '" + d + "'";
    if (std::system(cmd.c_str()) != 0) std::abort();
    return d;
  }();
  return dir + "/" + name;
}

inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& name) {
  const std::string path = InputPath(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();
  return path;
}

[[noreturn]] inline void Fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

inline void CheckPose(const Pose& pose, const char* what) {
  if (!IsFinite(pose)) Fail(what);
  if (!IsRotation(pose.linear(), 1e-6)) Fail(what);
}

// Runs `read` on the input; IoError is the documented failure, everything else aborts.
template <typename Fn>
void Expect(Fn&& read) {
  try {
    read();
  } catch (const io::IoError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception (not io::IoError): %s\n", e.what());
    std::abort();
  }
}

}  // namespace handeye::fuzz
