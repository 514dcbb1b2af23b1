# glserve_render_version(<header> <file>...): generates a header whose
# glserve::kRenderVersion is the SHA-256 of every given file's name and bytes
# (the sources that decide a frame's bytes: model/, renderer/, codec/, the
# embedded shaders, the house), regenerated whenever one of them changes. The
# ETag starts from it, so no change to what draws or encodes a frame can keep
# an old ETag. The list of files is written beside the header
# (<header>.inputs) for the test that checks this.
function(glserve_render_version header)
  set(list_file "${header}.inputs")
  string(REPLACE ";" "\n" lines "${ARGN}")
  file(WRITE "${list_file}.new" "${lines}\n")
  # Rewritten only when the list changes, so that a configure alone rebuilds nothing.
  file(COPY_FILE "${list_file}.new" "${list_file}" ONLY_IF_DIFFERENT)
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${CMAKE_COMMAND}" "-DHEADER=${header}" "-DINPUT_LIST=${list_file}" "-DROOT=${CMAKE_SOURCE_DIR}"
            -P "${CMAKE_SOURCE_DIR}/cmake/render_version_script.cmake"
    DEPENDS ${ARGN} "${list_file}" "${CMAKE_SOURCE_DIR}/cmake/render_version_script.cmake"
    COMMENT "Hashing the sources that decide a frame's bytes"
    VERBATIM)
endfunction()
