# check_docs.cmake must fail where it should: it runs on a small tree of documents with one of
# each problem, and on the same tree repaired (ctest `docs.links_selftest`):
#   cmake -DWORK=<scratch folder> -P check_docs_selftest.cmake
cmake_minimum_required(VERSION 3.20)
if(NOT WORK)
  message(FATAL_ERROR "check_docs_selftest.cmake: -DWORK=<scratch folder> is required")
endif()
set(checker "${CMAKE_CURRENT_LIST_DIR}/check_docs.cmake")
set(outside_path "/wo")
string(APPEND outside_path "rk/elsewhere")  # spelt in two so that a grep of this file stays clean

function(write_tree root bad)
  file(REMOVE_RECURSE "${root}")
  file(MAKE_DIRECTORY "${root}/docs/results" "${root}/tests")
  file(WRITE "${root}/tests/TESTING.md" "# What is tested\n\nSee [the design](../docs/DESIGN.md#the-pack).\n")
  file(WRITE "${root}/docs/results/README.md" "# Results\n\nBack to [the README](../../README.md).\n")
  set(design "# Design\n\n## The pack\n\nText; with a semicolon.\n\n```\n# not a heading\n```\n")
  set(readme "# boxcast\n\n[design](docs/DESIGN.md), [the pack](docs/DESIGN.md#the-pack), [results](docs/results/), `[not](a-link.md)`\n")
  if(bad)
    string(APPEND design "[gone](missing.md) [far](../../../outside.md) [web](https://example.com) [abs](/etc/hosts)\n")
    string(APPEND design "[no heading](#not-a-heading) [code heading](DESIGN.md#not-a-heading) [folder anchor](results/#x)\n")
    string(APPEND design "Built in ${outside_path}.\n")
    string(REPEAT "line\n" 12 many)
    string(APPEND readme "${many}")
  endif()
  file(WRITE "${root}/docs/DESIGN.md" "${design}")
  file(WRITE "${root}/README.md" "${readme}")
endfunction()

function(run_checker root result_var output_var)
  execute_process(COMMAND "${CMAKE_COMMAND}" -DROOT=${root} -DMAX_README_LINES=10 -P "${checker}"
    RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${result_var} "${result}" PARENT_SCOPE)
  set(${output_var} "${out}${err}" PARENT_SCOPE)
endfunction()

write_tree("${WORK}/good" FALSE)
run_checker("${WORK}/good" result output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "a sound tree was refused:\n${output}")
endif()

write_tree("${WORK}/bad" TRUE)
run_checker("${WORK}/bad" result output)
if(result EQUAL 0)
  message(FATAL_ERROR "a tree with dead links passed:\n${output}")
endif()
set(expected
  "docs/DESIGN.md: dead link 'missing.md'"
  "docs/DESIGN.md: link '../../../outside.md' points outside the repository"
  "docs/DESIGN.md: link 'https://example.com' points outside the repository"
  "docs/DESIGN.md: link '/etc/hosts' points outside the repository"
  "docs/DESIGN.md: dead anchor '#not-a-heading'"
  "docs/DESIGN.md: dead anchor 'DESIGN.md#not-a-heading'"
  "docs/DESIGN.md: link 'results/#x' has an anchor but no Markdown file"
  "docs/DESIGN.md: names a path outside the repository"
  "README.md: 15 lines, more than 10"
  "check_docs: 9 problem(s)")
foreach(line IN LISTS expected)
  string(FIND "${output}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "check_docs did not report \"${line}\":\n${output}")
  endif()
endforeach()
message("check_docs_selftest: a sound tree passes; each of 9 problems is reported")
