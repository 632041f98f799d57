#include <gtest/gtest.h>

#include "support/warning_guard.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  librarian::testing::install_warning_guard();
  return RUN_ALL_TESTS();
}
