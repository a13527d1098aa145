// `sightline fuzz` and `sightline fuzz merge`.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace sightline {

struct FuzzOptions {
  std::string op;
  std::string kernels = "float,double,filtered";
  std::string families;  // comma-separated; empty: all
  std::uint64_t cases = 1000000;
  std::uint64_t seed = 1;
  unsigned jobs = 0;  // 0: all cores
  std::string shard = "0/1";
  std::string out;  // empty: write nothing
  std::size_t keep = 100;
  bool shrink = true;
  bool kernels_given = false;             // --kernel was on the command line (else subjects run alone)
  std::vector<std::string> subjects;      // commands of external subjects (docs/subjects.md)
  std::vector<std::string> subject_names; // their row names, in order (default: the command)
  int timeout_ms = 10000;                 // per subject request, start-up excluded
};

// Set by the SIGINT handler: campaigns stop at the next chunk and keep what they found.
std::atomic<bool>& stop_requested();
void install_interrupt_handler();

int run_fuzz(const FuzzOptions& options);
int run_fuzz_merge(const std::vector<std::string>& dirs, const std::string& out);

// Creates (if needed) and checks that `dir` is a writable directory; throws Error(io_error).
void prepare_output_directory(const std::string& dir);

}  // namespace sightline
