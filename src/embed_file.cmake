# Generates a C++ source that holds a text file as a byte array (cmake -P):
#   cmake -DINPUT=<file> -DOUTPUT=<cpp> -DNAMESPACE=<ns> -DFUNCTION=<name> -P embed_file.cmake
# The function returns std::string_view over the file's bytes. A byte array, not a
# raw string literal, so that any content (and any length) is safe.
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
# 16 bytes per line.
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){16})" "\\1\n    " bytes "${bytes}")
get_filename_component(name "${INPUT}" NAME)
file(WRITE "${OUTPUT}.in" "// Generated at build time by src/embed_file.cmake from ${name}. Do not edit.
#include <string_view>

namespace ${NAMESPACE} {

namespace {
const char kEmbedded[] = {
    ${bytes}
    0x00};
}  // namespace

std::string_view ${FUNCTION}() { return std::string_view(kEmbedded, ${size}); }

}  // namespace ${NAMESPACE}
")
# Replace the output only when it changed (no needless recompiles).
execute_process(COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${OUTPUT}.in" "${OUTPUT}")
file(REMOVE "${OUTPUT}.in")
