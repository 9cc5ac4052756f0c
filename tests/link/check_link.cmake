# cmake -DCLOSURE=file -DFORBIDDEN="a;b" -DBINARY=path -DSYMBOLS=regex -DNM=nm -P check_link.cmake
# Fails when the program's link closure (written at configure time by tests/link) names one of
# FORBIDDEN, or when its binary defines a symbol matching SYMBOLS (nm -C): the first catches a
# library linked by mistake, the second code of it that was actually pulled in.
cmake_policy(SET CMP0057 NEW)
file(STRINGS "${CLOSURE}" closure)
set(found)
foreach(lib IN LISTS FORBIDDEN)
  if(lib IN_LIST closure)
    list(APPEND found ${lib})
  endif()
endforeach()
if(found)
  # On one line (FATAL_ERROR wraps its text), for the test that expects this failure.
  message(STATUS "forbidden: ${found}")
  message(FATAL_ERROR "${BINARY} links ${found} (its link closure: ${closure})")
endif()
execute_process(COMMAND ${NM} -C --defined-only "${BINARY}" OUTPUT_VARIABLE symbols
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${BINARY}")
endif()
# The symbol alone: a pattern that also takes its whole line backtracks over every line of a
# sanitizer build's symbol table (minutes), where this one scan takes a second.
string(REGEX MATCH "${SYMBOLS}" hit "${symbols}")
if(hit)
  message(FATAL_ERROR "${BINARY} holds code it should not link: ${hit}")
endif()
message(STATUS "${BINARY}: none of ${FORBIDDEN} linked, no symbol matching ${SYMBOLS}")
