#include "swarmform/error.hpp"

namespace swarmform {

static std::string compose(const std::string& file, const std::string& field,
                           const std::string& problem) {
  std::string text = file.empty() ? std::string("<input>") : file;
  if (!field.empty()) text += ": " + field;
  return text + ": " + problem;
}

InputError::InputError(std::string file, std::string field, std::string problem)
    : std::runtime_error(compose(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

int exit_code_of(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e) || dynamic_cast<const InfeasibleError*>(&e))
    return kExitBadInput;
  return kExitNotFormed;
}

}  // namespace swarmform
