# The bad-input corpus (README.md): one test per program folder under cases/ (label integration).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB programs LIST_DIRECTORIES true CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/cases
     ${CMAKE_CURRENT_SOURCE_DIR}/cases/*)
foreach(program ${programs})
  add_test(NAME bad_inputs.${program}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_inputs.py
            --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --only ${program})
  set_tests_properties(bad_inputs.${program} PROPERTIES LABELS integration TIMEOUT 900)
endforeach()
