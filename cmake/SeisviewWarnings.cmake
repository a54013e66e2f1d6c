# Warnings on and clean for every seisview target; sanitizers when asked.
add_library(seisview_options INTERFACE)
target_compile_options(seisview_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(SEISVIEW_SANITIZE)
  target_compile_options(seisview_options INTERFACE -fsanitize=address,undefined
                                                    -fno-sanitize-recover=undefined
                                                    -fno-omit-frame-pointer)
  target_link_options(seisview_options INTERFACE -fsanitize=address,undefined)
endif()
