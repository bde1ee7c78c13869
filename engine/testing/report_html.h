// Test support: reading what `ladder report` wrote into its index.html.
#ifndef LADDER_TESTING_REPORT_HTML_H_
#define LADDER_TESTING_REPORT_HTML_H_

#include <regex>
#include <string>
#include <vector>

namespace ladder::testing {

/// The src of every <img> of a report page, in page order.
inline std::vector<std::string> ImagesOf(const std::string& html) {
  std::vector<std::string> out;
  const std::regex img(R"re(<img src="([^"]+)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator();
       ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

}  // namespace ladder::testing

#endif  // LADDER_TESTING_REPORT_HTML_H_
