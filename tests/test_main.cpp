// Test entry point that fails when no test ran (an empty filter or binary
// must not pass).
#include <gtest/gtest.h>

#include "silt/app/thread_policy.h"

int main(int argc, char** argv) {
  silt::preferShortSpinning(argv);  // as the command line: tests run side by side (ctest -j) do not crawl
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  if (::testing::UnitTest::GetInstance()->test_to_run_count() == 0) {
    std::fprintf(stderr, "silt_tests: no test ran\n");
    return 1;
  }
  return result;
}
