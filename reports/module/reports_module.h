/* The reports module's entry point: what `ladder report` and `ladder render` call.
 *
 * The reports (figures, the claims table, trajectory drawings and animations) are drawn with
 * OpenCV, and an animation needs its video codecs: some 245 shared libraries in all. The `ladder`
 * executable does not link them. It loads this module (`lib/ladder/ladder-reports.so` beside the
 * executable's folder, or the file LADDER_REPORTS_MODULE names) when one of those two commands
 * runs, so that every other command starts fast and still works where OpenCV or a codec is
 * missing (docs/design.md).
 *
 * Plain C structs cross the boundary, and errors come back as an exit code and a message, never
 * as exceptions. The module and the executable come from one build: the entry checks the
 * version the caller asks for, and the table grows append-only (struct_size). */
#ifndef LADDER_REPORTS_MODULE_H_
#define LADDER_REPORTS_MODULE_H_

#include <stddef.h> /* NOLINT(modernize-deprecated-headers): a C header */
#include <stdint.h> /* NOLINT(modernize-deprecated-headers) */

#ifdef __cplusplus
extern "C" {
#endif

#define LADDER_REPORTS_MODULE_VERSION 2u
#define LADDER_REPORTS_MODULE_ENTRY "ladder_reports_module_entry"

/* `ladder report DB -o DIR [--spec FILE] [--experiment ID]...`. */
typedef struct ladder_report_request {
  const char* db;
  const char* out_dir;
  const char* spec;              /* "" or NULL: the paper's spec */
  const int64_t* experiment_ids; /* the experiments to report, compared if two or more */
  size_t experiment_count;       /* 0: the newest experiment */
} ladder_report_request;

typedef struct ladder_report_summary {
  char index_html[4096];
  int64_t experiment_id;    /* the first (or only) experiment reported */
  int32_t experiment_count; /* how many were reported */
  int32_t figures;
  int32_t no_data;        /* figures drawn as "no data" */
  int32_t claims_checked; /* 0 when the spec sets claims = false */
  int32_t claims_hold, claims_fail, claims_no_data;
  double seconds;
  char note[1024]; /* a sentence for the user (the spec chosen for them), or "" */
} ladder_report_summary;

/* `ladder render DB --run ID -o FILE [--optimal] [--fps N] [--seconds S]`. */
typedef struct ladder_render_request {
  const char* db;
  int64_t run_id;
  const char* out; /* .png, .svg, .webm, .mp4 or .avi */
  int32_t optimal; /* overlay the reference motion */
  double fps;
  double seconds;
} ladder_render_request;

/* Each function returns the exit code of the command (0 done, 1 runtime failure, 2 bad input)
 * and, unless 0, writes one sentence saying what went wrong into `error` (NUL-terminated, cut
 * to error_size). */
typedef struct ladder_reports_module {
  uint32_t version;     /* LADDER_REPORTS_MODULE_VERSION of the module */
  uint32_t struct_size; /* sizeof(ladder_reports_module) of the module */
  const char* engine_version;
  int (*write_report)(const ladder_report_request* request, ladder_report_summary* summary,
                      char* error, size_t error_size);
  int (*render_run)(const ladder_render_request* request, char* error, size_t error_size);
} ladder_reports_module;

/* NULL when the module cannot serve `version`. */
typedef const ladder_reports_module* (*ladder_reports_module_entry_fn)(uint32_t version);

#ifdef __cplusplus
}
#endif

#endif /* LADDER_REPORTS_MODULE_H_ */
