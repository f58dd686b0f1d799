// Temporary until the prefilter stage (issue 5) is merged into this branch.
#include "dgpos/pipeline/mission_report.hpp"

namespace dgpos::pipeline {
Result<ImuSeries> RunPrefilterStage(const ImuSeries&, const std::string& method, const std::string&, const ProgressFn&,
                                    MissionReportData*) {
  return Error{"", 0, "processing.prefilter", "prefilter '" + method + "' is not available in this build"};
}
}  // namespace dgpos::pipeline
