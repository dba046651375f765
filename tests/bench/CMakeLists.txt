# Benchmarks print figures; they are built with the tests but not run by ctest.
find_package(benchmark REQUIRED)
