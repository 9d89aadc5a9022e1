// The error every loader and validator throws on bad input: it names the file, the field and
// the problem, and the programs turn it into exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace swarmform {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string problem);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, field_, problem_;
};

// A problem with a well-formed input that has no solution (a pattern that cannot fit, robots
// that cannot be placed). Also exit code 2: the user must change the scenario.
class InfeasibleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The exit codes of every program (docs/design.md).
inline constexpr int kExitDone = 0;           // the formation was completed (or the work done)
inline constexpr int kExitNotFormed = 1;      // it was not: step limit, a process lost, ...
inline constexpr int kExitBadInput = 2;       // bad input or usage; the message names the field
inline constexpr int kExitInterrupted = 130;  // Ctrl-C

// What a failure escaping a program means: bad input (InputError, InfeasibleError) is
// kExitBadInput, anything else kExitNotFormed.
int exit_code_of(const std::exception& e);

}  // namespace swarmform
