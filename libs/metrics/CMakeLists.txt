visform_library(metrics
  SOURCES src/run_log.cpp src/summary.cpp src/run_folder.cpp src/run_files.cpp src/band.cpp
          src/string_report.cpp
  DEPS visform::scenario visform::model nlohmann_json::nlohmann_json)
target_compile_definitions(visform_metrics PRIVATE VISFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
