# The sanitized build (included by CMakeLists.txt when INFLATE_OUTER_BUILD is set; configured and
# built by cmake/sanitizers.cmake of the outer build into build/sanitized with clang).
#
# Every library of the project but fem_reference is compiled again with AddressSanitizer,
# UndefinedBehaviorSanitizer (every finding fatal) and libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link; outside a fuzzer the ASan runtime's empty coverage hooks take it).
# From them: the unit tests of those folders, `inflate`, and the fuzz targets of fuzz/.
# fem_reference (deal.II: ~20 s per file with gcc, more with the sanitizers) and the verification
# cases are linked from the outer build's Release libraries, uninstrumented: `inflate run
# --solver fem` and `inflate verify` work in the sanitized inflate, but only the project's
# non-deal.II code is checked.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the sanitized build needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}")
endif()
add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                    -fsanitize=fuzzer-no-link)
add_link_options(-fsanitize=address,undefined)

# The outer build's libraries (its build has finished them before this build starts).
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG})
  set(DEAL_II_TARGET_CONFIG_INCLUDED TRUE)
endif()
add_library(fem_reference STATIC IMPORTED GLOBAL)
set_target_properties(fem_reference PROPERTIES IMPORTED_LOCATION ${INFLATE_OUTER_BUILD}/fem_reference/libfem_reference.a)
target_link_libraries(fem_reference INTERFACE mechanics geometry ${DEAL_II_TARGET_RELEASE} gmsh_api)
add_library(verification STATIC IMPORTED GLOBAL)
set_target_properties(verification PROPERTIES IMPORTED_LOCATION ${INFLATE_OUTER_BUILD}/verification/libverification.a)
target_link_libraries(verification INTERFACE inflate_driver fem_reference gas nlohmann_json::nlohmann_json GSL::gsl)

add_subdirectory(geometry)
add_subdirectory(gas)
add_subdirectory(contact)
add_subdirectory(mechanics)
add_subdirectory(springmass)
add_subdirectory(apps)
add_subdirectory(tests)
add_subdirectory(fuzz)
