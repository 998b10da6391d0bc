#pragma once
// Errors that carry their context (file, field, robot, topic) up to one place
// that prints them.

#include <stdexcept>
#include <string>

namespace visform::core {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad input (scenario, command line, message): the program exits with code 2.
class InputError : public Error {
 public:
  using Error::Error;
};

}  // namespace visform::core
