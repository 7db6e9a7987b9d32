// Common main of all GoogleTest executables: invalid floating-point
// operations raise SIGFPE (as adamantine's tests/main.cc), so that a NaN
// produced anywhere fails the test instead of slipping into a comparison.
// A skipped test is reported to ctest as skipped, not as passed.
// MPI is initialised first (the FE far field lives on a distributed
// triangulation), with one thread per rank left to TBB's defaults.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cfenv>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(
    argc, argv, dealii::numbers::invalid_unsigned_int);
  feenableexcept(FE_INVALID);
  ::testing::InitGoogleTest(&argc, argv);
  const int status = RUN_ALL_TESTS();
  // GoogleTest exits with 0 when a test skipped itself (GTEST_SKIP), which
  // ctest would count as passed: report 77 instead, which tests/CMakeLists.txt
  // declares as SKIP_RETURN_CODE, unless something failed.
  if (status == 0 &&
      ::testing::UnitTest::GetInstance()->skipped_test_count() > 0)
    return 77;
  return status;
}
