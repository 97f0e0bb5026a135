jdt_solve_exe = executable('jdt-solve', 'solve.c', dependencies: libjdt_dep, install: true)
jdt_trace_exe = executable('jdt-trace', 'trace.c', dependencies: libjdt_dep, install: true)
