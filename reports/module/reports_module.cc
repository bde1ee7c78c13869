// The reports module (reports_module.h): the C entry point `ladder` loads for `report` and
// `render`, over the reports library.
#include "reports_module.h"

#include <cstring>
#include <exception>
#include <string>

#include "error.h"
#include "report.h"
#include "version.h"

namespace {

void Say(const std::string& message, char* error, size_t error_size) {
  if (error == nullptr || error_size == 0) return;
  const size_t n = std::min(message.size(), error_size - 1);
  std::memcpy(error, message.data(), n);
  error[n] = '\0';
}

// Runs `work`, turning what it throws into an exit code and a message: nothing crosses the C
// boundary as an exception.
template <typename Work>
int Guarded(Work&& work, char* error, size_t error_size) {
  try {
    work();
    return 0;
  } catch (const ladder::Error& e) {
    Say(e.what(), error, error_size);
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    Say(std::string("internal error in the reports module: ") + e.what(), error, error_size);
    return static_cast<int>(ladder::ExitCode::kRuntimeFailure);
  } catch (...) {
    Say("internal error in the reports module", error, error_size);
    return static_cast<int>(ladder::ExitCode::kRuntimeFailure);
  }
}

std::string Text(const char* s) {
  return s == nullptr ? std::string() : std::string(s);
}

int WriteReport(const ladder_report_request* request, ladder_report_summary* summary, char* error,
                size_t error_size) {
  return Guarded(
      [&] {
        ladder::reports::ReportOptions options;
        options.db = Text(request->db);
        options.out_dir = Text(request->out_dir);
        options.spec = Text(request->spec);
        if (request->experiment_ids != nullptr) {
          options.experiment_ids.assign(request->experiment_ids,
                                        request->experiment_ids + request->experiment_count);
        }
        const ladder::reports::ReportSummary s = ladder::reports::WriteReport(options);
        *summary = ladder_report_summary{};
        Say(s.index_html, summary->index_html, sizeof summary->index_html);
        Say(s.note, summary->note, sizeof summary->note);
        summary->experiment_id = s.experiment_id;
        summary->experiment_count = static_cast<int32_t>(s.experiment_ids.size());
        summary->figures = s.figures;
        summary->no_data = s.no_data;
        summary->claims_checked = s.claims_checked ? 1 : 0;
        summary->claims_hold = s.claims_hold;
        summary->claims_fail = s.claims_fail;
        summary->claims_no_data = s.claims_no_data;
        summary->seconds = s.seconds;
      },
      error, error_size);
}

int RenderRun(const ladder_render_request* request, char* error, size_t error_size) {
  return Guarded(
      [&] {
        ladder::reports::RenderOptions options;
        options.db = Text(request->db);
        options.run_id = request->run_id;
        options.out = Text(request->out);
        options.optimal = request->optimal != 0;
        options.fps = request->fps;
        options.seconds = request->seconds;
        ladder::reports::RenderRun(options);
      },
      error, error_size);
}

const ladder_reports_module kModule = {LADDER_REPORTS_MODULE_VERSION, sizeof(ladder_reports_module),
                                       LADDER_VERSION " " LADDER_GIT_DESCRIBE, &WriteReport,
                                       &RenderRun};

}  // namespace

extern "C" __attribute__((visibility("default"))) const ladder_reports_module*
ladder_reports_module_entry(uint32_t version) {
  return version == LADDER_REPORTS_MODULE_VERSION ? &kModule : nullptr;
}
