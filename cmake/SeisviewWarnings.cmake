# Warnings on and clean for every seisview target; sanitizers when asked.
add_library(seisview_options INTERFACE)
target_compile_options(seisview_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(SEISVIEW_SANITIZE)
  target_compile_options(seisview_options INTERFACE -fsanitize=address,undefined
                                                    -fno-sanitize-recover=undefined
                                                    -fno-omit-frame-pointer)
  target_link_options(seisview_options INTERFACE -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's flow analysis is unreliable on sanitizer-instrumented code: it warns inside
    # libstdc++'s <regex> about members that are initialised.
    target_compile_options(seisview_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
