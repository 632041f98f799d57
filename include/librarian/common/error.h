#pragma once
/// @file
/// Typed errors shared by every module.
///
/// Setup and input problems are exceptions with a message that names what was wrong and
/// where (file, field, line). Inside a control cycle nothing throws: the hardware interfaces
/// return a status instead (see librarian/hal/status.h).

#include <stdexcept>
#include <string>

namespace librarian {

/// Bad input from a user: a file, a field, an argument. The command line maps it to exit 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure while doing the work (a device that does not answer, a renderer that cannot
/// start). The command line maps it to exit 1.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace librarian
