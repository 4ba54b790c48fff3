# Benchmarks: Google Benchmark executables, built but not run by CTest.
