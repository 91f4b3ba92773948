# fcs_campaign: Monte Carlo campaigns over the core (campaign files, dispersion sampling, runs on
# threads, runs.csv / summary.json with intervals and sensitivity / worst-run config trees, the
# journal that resume continues, --until, rerun). No DDS. Campaign files are a file kind
# of fcs_config's schema (campaign_schema.cpp, on fcs_config's internal headers in config/src):
# validated and read like every config file, dispersions set and written through the scenario's table.
add_library(fcs_campaign STATIC
  src/random.cpp
  src/campaign_schema.cpp
  src/campaign_loader.cpp
  src/sample.cpp
  src/runner.cpp
  src/scenario_tree.cpp
  src/text.cpp
  src/outputs.cpp
  src/statistics.cpp
  src/summary.cpp
  src/driver.cpp
  src/rerun.cpp
)
target_include_directories(fcs_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../config/src)
find_package(Threads REQUIRED)
target_link_libraries(fcs_campaign PUBLIC fcs_loop fcs_config PRIVATE fcs_io yaml-cpp Threads::Threads fcs_warnings)
