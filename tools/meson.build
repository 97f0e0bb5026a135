jdt_solve_exe = executable('jdt-solve', 'solve.c', dependencies: libjdt_dep, install: true)
jdt_trace_exe = executable('jdt-trace', 'trace.c', dependencies: libjdt_dep, install: true)
jdt_bench_query_exe = executable('jdt-bench-query', 'bench_query.c', dependencies: libjdt_dep)
jdt_control_exe = executable('jdt-control', 'control.c', dependencies: [libjdt_dep, m_dep], install: true)
