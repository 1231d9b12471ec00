# Turns a GLSL file into a C++ header with one raw string literal (run at build time).
file(READ ${IN} text)
file(WRITE ${OUT} "// Generated from ${IN}; edit the .glsl file.\n#pragma once\ninline constexpr const char* ${VAR} = R\"glsl(${text})glsl\";\n")
