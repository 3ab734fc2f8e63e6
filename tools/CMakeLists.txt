# Benchmarks (Google Benchmark). Speed is measured here, never asserted in tests.
find_package(benchmark REQUIRED)
add_subdirectory(bench)
