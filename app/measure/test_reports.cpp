#include "measure/test_reports.h"

#include <sstream>

namespace strata::app {

namespace {

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        // XML 1.0 has no place for other control characters.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
          o += '?';
        else
          o += c;
    }
  }
  return o;
}

}  // namespace

std::string junitXml(const std::vector<JunitCase>& cases) {
  int failures = 0;
  double total = 0;
  for (const auto& c : cases) {
    failures += !c.failure.empty();
    total += c.seconds;
  }
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites tests=\"" << cases.size() << "\" failures=\"" << failures << "\" time=\""
    << total << "\">\n  <testsuite name=\"strata test\" tests=\"" << cases.size()
    << "\" failures=\"" << failures << "\" errors=\"0\" time=\"" << total << "\">\n";
  for (const auto& c : cases) {
    o << "    <testcase classname=\"golden\" name=\"" << xmlEscape(c.name) << "\" time=\""
      << c.seconds << "\">\n";
    if (!c.failure.empty()) {
      const std::string first = c.failure.substr(0, c.failure.find('\n'));
      o << "      <failure message=\"" << xmlEscape(first) << "\">" << xmlEscape(c.failure)
        << "</failure>\n";
    }
    if (!c.output.empty()) o << "      <system-out>" << xmlEscape(c.output) << "</system-out>\n";
    o << "    </testcase>\n";
  }
  o << "  </testsuite>\n</testsuites>\n";
  return o.str();
}

std::string powerTable(const std::vector<PowerRow>& rows) {
  std::ostringstream o;
  o << "| test | M / R | perturbation | must turn red | red in | smallest detectable bias "
       "(power 0.9) |\n| --- | --- | --- | --- | ---: | --- |\n";
  for (const auto& r : rows) {
    o << "| " << r.test << " | " << r.estimates << " / " << r.testEstimates << " | " << r.variant
      << " | " << (r.layers.empty() ? "nothing" : r.layers) << " | " << r.red << " of " << r.runs
      << " | " << r.detectable << " |\n";
  }
  o << "\n(M reference estimates, R estimates averaged per run; unchanged graphs must stay "
       "green: their \"red in\" counts false alarms, at a stated rate of "
    << (rows.empty() ? 0.0 : rows.front().falseAlarm) << " per graph and run.)\n";
  return o.str();
}

}  // namespace strata::app
