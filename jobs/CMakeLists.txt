# jobs: ISO 9283 test geometry, programs, metrics, runs and reports (in process; the server schedules them).
add_library(rds_jobs iso_geometry.cpp iso_paths.cpp fine_trace.cpp iso_metrics.cpp iso_spec.cpp iso_run.cpp iso_batch.cpp iso_report.cpp
            iso_report_page.cpp sqlite_store.cpp job_runner.cpp)
target_link_libraries(rds_jobs PUBLIC rds_session nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3)
# report.html inlines d3 (Debian libjs-d3), read when the report is written.
find_file(RDS_D3_JS d3.min.js PATHS /usr/share/javascript/d3 NO_DEFAULT_PATH)
if(NOT RDS_D3_JS)
  message(FATAL_ERROR "d3.min.js not found: apt install libjs-d3 (scripts/install-deps.sh)")
endif()
set_source_files_properties(iso_report.cpp PROPERTIES COMPILE_DEFINITIONS RDS_D3_JS="${RDS_D3_JS}")
