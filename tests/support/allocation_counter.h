#pragma once
// Global operator new counter for the tests that check that a loop does not allocate. Link
// tests/support/allocation_counter.cc into that test binary only: it replaces the global
// allocation functions for the whole process.

namespace heliadapt::testing {

/// Number of global operator new calls so far in this process.
long AllocationCount();

}  // namespace heliadapt::testing
