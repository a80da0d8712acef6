# Build-time shader check (cmake -P): expands the include rule of shaders/README.md
# "Includes" the way both runners do (a line `#include "NAME.glsl"` becomes that
# file's text), writes the result to OUT (keeping the stage's extension) and
# compiles it with glslangValidator, so a snippet is checked where it is used.
#   -DSHADER=shaders/x.frag -DOUT=build/shader-check/x.frag -DVALIDATOR=glslangValidator
file(READ ${SHADER} text)
get_filename_component(dir ${SHADER} DIRECTORY)
string(REGEX MATCHALL "#include \"[^\"\n]*\"" directives "${text}")
foreach(directive IN LISTS directives)
  string(REGEX REPLACE "#include \"(.*)\"" "\\1" name "${directive}")
  file(READ ${dir}/${name} snippet)
  string(REPLACE "${directive}\n" "${snippet}" text "${text}")
endforeach()
file(WRITE ${OUT} "${text}")
execute_process(COMMAND ${VALIDATOR} ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "glslangValidator refused ${SHADER} (included snippets expanded in ${OUT})")
endif()
