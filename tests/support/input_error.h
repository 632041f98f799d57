#pragma once
// The message of the InputError a call throws; a test failure when it throws none.

#include <gtest/gtest.h>

#include <string>

#include "librarian/common/error.h"

namespace librarian::testing {

template <typename Call>
std::string input_error_of(Call call) {
  try {
    call();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

}  // namespace librarian::testing
