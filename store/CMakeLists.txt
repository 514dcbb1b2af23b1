# store: what lasts between starts, on disk: baked model files (versioned,
# checksummed), the cache of --models files, uploaded models, written so that a
# crash leaves all of a thing or none of it. No GL, no HTTP.
add_library(store
  bake_cache.cpp
  baked_file.cpp
  durable_file.cpp
  model_store.cpp
  sha256.cpp)
target_include_directories(store PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(store
  PUBLIC model
  PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json)
