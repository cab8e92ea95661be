# Run at build time (cmake -P): crumble.1 from `crumble --help`, with each subcommand's
# --help as a section (help2man reads only the top-level help).
file(MAKE_DIRECTORY ${WORK})
set(inc "[COMMANDS]\n")
foreach(sub run sweep analyze boxcount movie params bench)
  execute_process(COMMAND ${CRUMBLE} ${sub} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${CRUMBLE} ${sub} --help failed (${rc})")
  endif()
  string(REPLACE "${CRUMBLE}" "crumble" help "${help}")  # CLI11 prints argv[0]
  string(REPLACE "\\" "\\e" help "${help}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" help "${help}")
  string(APPEND inc ".SS \"crumble ${sub}\"\n.nf\n${help}.fi\n")
endforeach()
string(APPEND inc "[FILES]\n.TP\n.I PREFIX/share/crumble/examples\n"
       "cases: quick.toml (48 x 48, a few minutes), paper.toml (the paper's 200 x 200), pair/, sweep/, python/\n"
       ".TP\n.I PREFIX/share/crumble/docs\nthe documentation (Markdown; README.md and ARCHITECTURE.md in PREFIX/share/crumble)\n"
       ".TP\n.I RUN_DIR/.lock\nheld by the one process writing a run directory\n")
file(WRITE ${WORK}/include.h2m "${inc}")
execute_process(COMMAND ${HELP2MAN} --no-info --section 1 --name "2D DEM of adhesive powders and their fracture"
                        --include ${WORK}/include.h2m --output ${OUT} ${CRUMBLE}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed (${rc})")
endif()
