# cmake -DBRECCIA=<exe> -DOUT=<file> -DVERSION=<v> -P man_page.cmake: the man
# page breccia(1), made from the CLI's own help (`breccia --help`, then
# `breccia help COMMAND` for each command), so it cannot drift from the program.
execute_process(COMMAND ${BRECCIA} --help OUTPUT_VARIABLE top RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${BRECCIA} --help failed (${rc})")
endif()
# troff: a leading '.' or "'" starts a request, a backslash an escape.
function(to_roff text out)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
string(TIMESTAMP today "%Y-%m-%d" UTC)
set(man ".TH BRECCIA 1 \"${today}\" \"breccia ${VERSION}\" \"User Commands\"\n")
string(APPEND man ".SH NAME\nbreccia \\- 2D discrete-element simulation of breakable convex polygon particles\n")
string(APPEND man ".SH SYNOPSIS\n.B breccia\n.I COMMAND\n[\\fIOPTIONS\\fR]\n.br\n.B breccia help\n.I COMMAND\n")
to_roff("${top}" top_r)
string(APPEND man ".SH DESCRIPTION\n.nf\n${top_r}.fi\n.SH COMMANDS\n")
# The command names: the indented first words of the "Subcommands:" section.
string(REGEX REPLACE ".*Subcommands:" "" subs "${top}")
string(REGEX MATCHALL "\n  [a-z0-9]+ " names "${subs}")
foreach(n ${names})
  string(STRIP "${n}" n)
  execute_process(COMMAND ${BRECCIA} help ${n} OUTPUT_VARIABLE h RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${BRECCIA} help ${n} failed (${rc})")
  endif()
  to_roff("${h}" h_r)
  string(APPEND man ".SS ${n}\n.nf\n${h_r}.fi\n")
endforeach()
string(APPEND man ".SH EXIT STATUS\n0 success; 1 a test failed; 2 a usage error or bad input; 130 or 143 stopped by "
       "SIGINT or SIGTERM (each running test left a checkpoint, and the command to resume it was printed).\n")
string(APPEND man ".SH FILES\nThe outputs of a run, column by column: docs/outputs.md of the source tree, "
       "installed as share/doc/breccia/outputs.md.\n")
file(WRITE ${OUT} "${man}")
