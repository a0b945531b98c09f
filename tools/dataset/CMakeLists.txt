# pushgn_dataset: the .pgnd push dataset (docs/dataset-format.md), its statistics and converters.
add_library(pushgn_dataset STATIC
  src/convert.cpp
  src/format.cpp
  src/motion.cpp
  src/reader.cpp
  src/split.cpp
  src/stats.cpp
  src/writer.cpp
)
# Consumers include "dataset.hpp" or "dataset/dataset.hpp"; src/ stays private.
target_include_directories(pushgn_dataset PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..  # "dataset/dataset.hpp"

                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pushgn_dataset PUBLIC pushgn PRIVATE nlohmann_json::nlohmann_json)
