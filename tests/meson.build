# One Check executable per area; suites double as meson test suites.
test_env = ['CK_DEFAULT_TIMEOUT=600']
foreach t : [
    ['test-model', 'model'],
    ['test-errors', 'errors'],
    ['test-dp', 'dp'],
    ['test-trace', 'trace'],
    ['test-task', 'task'],
    ['test-resume', 'resume'],
  ]
  exe = executable(t[0], t[0] + '.c',
    dependencies: [libjdt_dep, check_dep, m_dep])
  test(t[0], exe, suite: t[1], env: test_env, timeout: 600)
endforeach

# White-box: the kernels against the rule they implement (static library,
# private header).
kernel_exe = executable('test-kernel', 'test-kernel.c',
  include_directories: [inc, include_directories('../libjdt')],
  c_args: jdt_c_args,
  link_with: libjdt.get_static_lib(),
  dependencies: [check_dep, m_dep, omp_dep])
test('test-kernel', kernel_exe, suite: 'kernel', env: test_env, timeout: 600)

test('test-tools', find_program('test-tools.sh'),
  args: [jdt_solve_exe, jdt_trace_exe], suite: 'tools', timeout: 300)
