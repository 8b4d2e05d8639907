#pragma once
// What `strata test` writes for machines and for the docs: JUnit XML for a CI system, and the
// Markdown table of its measured power (docs/golden-tests.md's table).
#include <string>
#include <vector>

namespace strata::app {

struct JunitCase {  // one JUnit testcase
  std::string name, failure, output;
  double seconds = 0;
};

std::string junitXml(const std::vector<JunitCase>& cases);

// One row of the power table: a test's unchanged graph or one of its perturbations.
struct PowerRow {
  std::string test, variant, layers;
  int red = 0, runs = 0;
  std::string detectable;
  int testEstimates = 0, estimates = 0;
  double falseAlarm = 0;
};

std::string powerTable(const std::vector<PowerRow>& rows);

}  // namespace strata::app
