// GoogleTest main under MPI: the same tests run on every rank of the communicator.
#include <cstring>

#include <gtest/gtest.h>

#include <Tpetra_Core.hpp>

int main(int argc, char** argv)
{
  // listing the tests (CTest's discovery at build time) starts no MPI: a
  // sanitized build would report Open MPI's own leaks and fail the build
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--gtest_list_tests") == 0) {
      ::testing::InitGoogleTest(&argc, argv);
      return RUN_ALL_TESTS();
    }
  }
  Tpetra::ScopeGuard scope(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (Tpetra::getDefaultComm()->getRank() != 0) {
    // one rank prints; every rank's result counts through the exit code
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS();
  int anyFailed = 0;
  Teuchos::reduceAll(*Tpetra::getDefaultComm(), Teuchos::REDUCE_MAX, failed, Teuchos::outArg(anyFailed));
  return anyFailed;
}
