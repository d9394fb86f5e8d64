# Fails, listing the files, when a C++ file of the tree differs from what clang-format (with the
# project's .clang-format) makes of it. Run by ctest as Format.ClangFormat.
file(GLOB_RECURSE files ${SOURCE_DIR}/framework/*.h ${SOURCE_DIR}/framework/*.cpp
     ${SOURCE_DIR}/lighting/*.h ${SOURCE_DIR}/lighting/*.cpp ${SOURCE_DIR}/tests/*.h ${SOURCE_DIR}/tests/*.cpp
     ${SOURCE_DIR}/bench/*.h ${SOURCE_DIR}/bench/*.cpp ${SOURCE_DIR}/python/*.h ${SOURCE_DIR}/python/*.cpp)
set(bad "")
foreach(f ${files})
  execute_process(COMMAND ${CLANG_FORMAT} --style=file --dry-run --Werror ${f}
                  WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    list(APPEND bad ${rel})
  endif()
endforeach()
if(bad)
  list(JOIN bad "\n  " text)
  message(FATAL_ERROR "not formatted as .clang-format asks (run clang-format -i on them):\n  ${text}")
endif()
list(LENGTH files n)
message(STATUS "${n} files formatted as .clang-format asks")
