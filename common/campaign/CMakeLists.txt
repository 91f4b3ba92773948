# fcs_campaign: Monte Carlo campaigns over the core (campaign files, dispersion sampling, runs on
# threads, runs.csv / summary.json / worst-run config trees). No DDS. The campaign loader reads YAML
# through fcs_config's YamlDoc (config/src/yaml_doc.hpp), so its errors read like the scenario loader's.
add_library(fcs_campaign STATIC
  src/random.cpp
  src/campaign_loader.cpp
  src/sample.cpp
  src/runner.cpp
  src/scenario_tree.cpp
  src/outputs.cpp
)
target_include_directories(fcs_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../config/src)
find_package(Threads REQUIRED)
target_link_libraries(fcs_campaign PUBLIC fcs_loop fcs_config PRIVATE yaml-cpp Threads::Threads fcs_warnings)
