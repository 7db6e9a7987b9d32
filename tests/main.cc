// Common main of all GoogleTest executables: invalid floating-point
// operations raise SIGFPE (as adamantine's tests/main.cc), so that a NaN
// produced anywhere fails the test instead of slipping into a comparison.
#include <gtest/gtest.h>

#include <cfenv>

int
main(int argc, char **argv)
{
  feenableexcept(FE_INVALID);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
