# glserve_embed(<header> <namespace> <file>...): generates a header with one
# std::string_view per file, so shaders, the page and the house travel inside
# the binary and a running server never reads a path it was given. A relative
# <file> is in the source tree; an absolute one anywhere (shader mutants).
function(glserve_embed header namespace)
  set(inputs "")
  foreach(file IN LISTS ARGN)
    if(IS_ABSOLUTE "${file}")
      list(APPEND inputs "${file}")
    else()
      list(APPEND inputs "${CMAKE_SOURCE_DIR}/${file}")
    endif()
  endforeach()
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${CMAKE_COMMAND}"
            "-DHEADER=${header}" "-DNAMESPACE=${namespace}" "-DINPUTS=${inputs}"
            -P "${CMAKE_SOURCE_DIR}/cmake/embed_files_script.cmake"
    DEPENDS ${inputs} "${CMAKE_SOURCE_DIR}/cmake/embed_files_script.cmake"
    COMMENT "Embedding ${namespace} resources"
    VERBATIM)
endfunction()
