# Run at every build (not only at configure time), so that run outputs and benchmark contexts
# name the commit the binary was built from; "+dirty" when the tree had uncommitted changes.
# In: SOURCE_DIR, TEMPLATE, OUTPUT, PROJECT_VERSION.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE EAAE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EAAE_GIT_COMMIT)
  set(EAAE_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD -- src include apps WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty)
    set(EAAE_GIT_COMMIT "${EAAE_GIT_COMMIT}+dirty")
  endif()
endif()
# configure_file leaves the output untouched when its content is unchanged: no rebuild.
configure_file(${TEMPLATE} ${OUTPUT} @ONLY)
