# The ThreadSanitizer build's own check (ALA_TSAN only; .ci/tsan.sh runs it with the parallel
# tests): a race made on purpose must be reported, a correct TBB handoff must not be.
add_executable(tsan_canary tsan_canary.cpp)
target_link_libraries(tsan_canary PRIVATE TBB::tbb ala_build_options)
add_test(NAME TsanCanary.ARaceIsReported COMMAND tsan_canary race)
set_tests_properties(TsanCanary.ARaceIsReported PROPERTIES
  PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race")
add_test(NAME TsanCanary.ATbbHandoffIsSeen COMMAND tsan_canary handoff)
set_tests_properties(TsanCanary.ATbbHandoffIsSeen PROPERTIES
  PASS_REGULAR_EXPRESSION "handoff: sum 1999000" FAIL_REGULAR_EXPRESSION "ThreadSanitizer")
