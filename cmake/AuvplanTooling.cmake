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

# auvplan_layout(TARGET PRIVATE|INTERFACE FOLDER...): TARGET includes from a directory that
# holds a link to each FOLDER of the source tree and nothing else, so `#include "x/y.h"`
# builds only when x is one of the folders the target may depend on. The links are made again
# at every configure (a folder dropped from the list is gone).
function(auvplan_layout target scope)
  set(dir ${PROJECT_BINARY_DIR}/layout/${target})
  file(REMOVE_RECURSE ${dir}) # removes the links, never what they point to
  file(MAKE_DIRECTORY ${dir})
  foreach(folder IN LISTS ARGN)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${dir}/${folder} SYMBOLIC)
  endforeach()
  target_include_directories(${target} ${scope} ${dir})
endfunction()
