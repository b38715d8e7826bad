# cmake -DIN=FILE -DOUT=HEADER -DNAME=IDENTIFIER -P embed_text.cmake: a text
# file as a C++ string constant, so that a resource (the report's CSS) is
# edited as its own file and compiled into graze.
file(READ "${IN}" text)
string(FIND "${text}" ")graze_embed\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} holds the raw string's delimiter")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${IN} by cmake/embed_text.cmake; edit that file.\n#pragma once\n\ninline constexpr const char ${NAME}[] = R\"graze_embed(${text})graze_embed\";\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
