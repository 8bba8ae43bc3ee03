# One place that sets the warning flags of a target (and treats none as noise).
function(tpsmooth_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(TPSMOOTH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
