#pragma once
// Test helper: counts the heap allocations made while an AllocationCounter is alive — through
// operator new and through malloc/calloc/realloc, which Eigen calls directly. A test binary gets it
// with dcgplan_count_allocations(TARGET) in CMake (it wraps malloc at link time).

namespace dcgplan::testing {

class AllocationCounter {
 public:
  AllocationCounter();   // starts counting from zero
  ~AllocationCounter();  // stops counting
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const;
};

}  // namespace dcgplan::testing
