# glserve_render_version(<header> BUILD <text> FILES <file>...): generates a
# header whose glserve::kRenderVersion is the SHA-256 of <text> (the compiler,
# its flags and the versions of the libraries that decide a frame's bytes)
# and of every file's name and bytes (the sources that decide them: model/,
# renderer/, codec/, the embedded shaders, the house), regenerated whenever one
# of them changes. The ETag starts from it, so no change to what draws or
# encodes a frame can keep an old ETag. The list is written beside the header
# (<header>.inputs: the <text> line, then the files) for the test that checks this.
function(glserve_render_version header)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "BUILD" "FILES")
  set(list_file "${header}.inputs")
  string(REPLACE ";" "\n" lines "${arg_FILES}")
  file(WRITE "${list_file}.new" "build: ${arg_BUILD}\n${lines}\n")
  # Rewritten only when the list changes, so that a configure alone rebuilds nothing.
  file(COPY_FILE "${list_file}.new" "${list_file}" ONLY_IF_DIFFERENT)
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${CMAKE_COMMAND}" "-DHEADER=${header}" "-DINPUT_LIST=${list_file}" "-DROOT=${CMAKE_SOURCE_DIR}"
            -P "${CMAKE_SOURCE_DIR}/cmake/render_version_script.cmake"
    DEPENDS ${arg_FILES} "${list_file}" "${CMAKE_SOURCE_DIR}/cmake/render_version_script.cmake"
    COMMENT "Hashing the sources that decide a frame's bytes"
    VERBATIM)
endfunction()
