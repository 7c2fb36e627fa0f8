#pragma once
// The one place where an error becomes an exit status (docs/architecture.md, "Errors"): bad
// input, a tpgx::ConfigError or anything derived from it (file and field named in its message),
// is 2; every other exception is 3 (an unexpected error, a bug to report). Nothing aborts: an
// exception thrown on a worker thread comes back to the caller through tpgx::ThreadPool and ends
// here like any other.
#include <exception>
#include <string>

namespace tpgx::cli {

// Exit statuses a script can test.
enum ExitCode : int {
  kOk = 0,
  kFailure = 1,   // the work ran and its answer is "no" (verification failed, ...)
  kBadInput = 2,  // a bad or missing file, field or argument
  kInternal = 3,  // an unexpected error
};

struct Failure {
  int status;           // 2 or 3
  std::string message;  // what() of the exception, or a sentence for a non-standard one
};

// Classifies an exception caught by main() (std::current_exception()).
Failure classify_failure(const std::exception_ptr& error);

}  // namespace tpgx::cli
