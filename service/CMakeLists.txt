# The service layers: nav <- adjust <- worker <- geotrajd; recorder uses storage.
add_subdirectory(nav)
add_subdirectory(adjust)
add_subdirectory(recorder)
