#pragma once
// Private to the bench area: the figures planbench reports, from the runs' figures.
#include "skyplan/bench/BenchmarkRunner.h"

namespace skyplan {
namespace planbench {

/// report.summaries, report.reference and report.references from report.planners (with the
/// time limit of report.settings).
void summarizeReport(BenchmarkReport& report);

}  // namespace planbench
}  // namespace skyplan
