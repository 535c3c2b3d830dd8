# Warning flags, probed once and applied per target.
include(CheckCCompilerFlag)
set(NG_WARNING_FLAGS "")
foreach(flag -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla
             -Wformat=2 -Wno-unused-parameter)
  string(MAKE_C_IDENTIFIER "HAVE${flag}" var)
  check_c_compiler_flag(${flag} ${var})
  if(${var})
    list(APPEND NG_WARNING_FLAGS ${flag})
  endif()
endforeach()

# ng_target_defaults(target): warnings, POSIX feature macro, include root.
function(ng_target_defaults target)
  target_compile_options(${target} PRIVATE ${NG_WARNING_FLAGS})
  target_compile_definitions(${target} PRIVATE _POSIX_C_SOURCE=200809L)
endfunction()
