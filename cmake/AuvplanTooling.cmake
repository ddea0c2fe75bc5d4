# Compiler launcher, warnings and sanitizers for every auvplan target.

find_program(AUVPLAN_CCACHE ccache)
if(AUVPLAN_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${AUVPLAN_CCACHE})
  message(STATUS "auvplan: using ccache (${AUVPLAN_CCACHE})")
endif()

# Warnings are attached to our own targets only; third-party headers are SYSTEM.
function(auvplan_set_warnings target)
  target_compile_options(${target} INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                             -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
                                             -Wdouble-promotion -Wformat=2)
  if(AUVPLAN_WERROR)
    target_compile_options(${target} INTERFACE -Werror)
  endif()
endfunction()

if(AUVPLAN_SANITIZE)
  message(STATUS "auvplan: AddressSanitizer + UndefinedBehaviorSanitizer enabled")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
