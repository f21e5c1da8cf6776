// The conformance thresholds as GoogleTest expectations, for the oracle tests that build
// their own scenes (conformance_suite.h has the thresholds and the comparison).
#ifndef FFRASTER_TESTS_ORACLE_EXPECT_CONFORMANCE_H
#define FFRASTER_TESTS_ORACLE_EXPECT_CONFORMANCE_H

#include <tests/oracle/conformance_suite.h>

#include <gtest/gtest.h>

#include <iostream>
#include <string>

namespace ffraster::oracle {

// Prints the run's numbers, expects the thresholds and some covered pixels, and writes the
// comparison images into output_dir/name when the run fails.
inline void expectConformance(const SceneRun& run, const std::string& name, const std::string& output_dir) {
  const ImageComparison& c = run.comparison;
  std::cout << "[ scene    ] " << name << ": " << summarize(c) << "\n";
  EXPECT_GE(c.percentIdentical(), kMinPercentIdentical) << name;
  EXPECT_GE(c.percentWithinOne(), kMinPercentWithinOne) << name;
  EXPECT_LE(c.percentCoverageMismatch(), kMaxPercentCoverageMismatch) << name;
  EXPECT_GT(c.covered_both, 0) << name;
  if (!run.passes()) writeComparisonImages(run, output_dir + "/" + name);
}

}  // namespace ffraster::oracle

#endif  // FFRASTER_TESTS_ORACLE_EXPECT_CONFORMANCE_H
