// `ladder report` and `ladder render` through the reports module (reports/module), loaded on
// demand so that the executable links no OpenCV.
#ifndef LADDER_CLI_REPORTS_LOADER_H_
#define LADDER_CLI_REPORTS_LOADER_H_

#include <string>

#include "reports_module.h"

namespace ladder {

/// The module's file: LADDER_REPORTS_MODULE if set, else lib/ladder/ladder-reports.so beside
/// the executable's folder (the build tree's and the installed layout).
std::string ReportsModulePath();

/// The loaded module's table (loaded once, kept until the process ends). @throws RuntimeFailure
/// naming the file and why it cannot be used (missing, a missing library it needs such as an
/// OpenCV codec, another version), and saying that every other command works without it.
const ladder_reports_module& ReportsModule(const std::string& command);

}  // namespace ladder

#endif  // LADDER_CLI_REPORTS_LOADER_H_
