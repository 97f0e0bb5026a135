executable('jdt-solve', 'solve.c', dependencies: libjdt_dep, install: true)
executable('jdt-trace', 'trace.c', dependencies: libjdt_dep, install: true)
