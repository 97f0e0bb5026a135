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

threads_dep = dependency('threads')
conc_exe = executable('test-concurrency', 'test-concurrency.c',
  dependencies: [libjdt_dep, check_dep, m_dep, threads_dep])
test('test-concurrency', conc_exe, suite: 'concurrency', env: test_env,
  timeout: 600)

# White-box: the kernels against the rule they implement (static library,
# private header).
kernel_exe = executable('test-kernel', 'test-kernel.c',
  include_directories: [inc, include_directories('../libjdt')],
  c_args: jdt_c_args,
  link_with: libjdt.get_static_lib(),
  dependencies: [check_dep, m_dep, omp_dep])
test('test-kernel', kernel_exe, suite: 'kernel', env: test_env, timeout: 600)
# avx512_on_avx2.h's intrinsics against their semantics written out
emul_exe = executable('test-emulation', 'test-emulation.c',
  include_directories: [inc, include_directories('../libjdt')],
  c_args: jdt_c_args,
  link_with: libjdt.get_static_lib(),
  dependencies: [m_dep])
test('test-emulation', emul_exe, suite: 'kernel', env: test_env, timeout: 300)
# the eight-lane kernels' AVX2 build on a CPU with AVX-512 too (skips
# elsewhere: the plain run takes the CPU's best)
test('test-kernel-avx2', kernel_exe, suite: 'kernel', env: test_env + ['JDT_KERNEL=avx2'],
  timeout: 600)
# the AVX-512 build that the CPU's vendor does not take: the gathers by
# VGATHER (JDT_KERNEL=avx512) or as loads (avx512sg); each skips where it
# is the plain run's or the CPU has no AVX-512
test('test-kernel-avx512', kernel_exe, suite: 'kernel', env: test_env + ['JDT_KERNEL=avx512'],
  timeout: 600)
test('test-kernel-avx512sg', kernel_exe, suite: 'kernel',
  env: test_env + ['JDT_KERNEL=avx512sg'], timeout: 600)

# The fuzz harnesses as replay drivers (no libFuzzer): the seed corpus
# and every regression input must run clean (tools/fuzz does the fuzzing).
fuzz_policy = executable('fuzz-policy-replay', 'fuzz/fuzz-policy.c',
  dependencies: [libjdt_dep])
test('fuzz-policy-replay', fuzz_policy,
  args: [meson.current_source_dir() / 'fuzz/corpus/policy',
         meson.current_source_dir() / 'fuzz/regressions/policy'],
  suite: 'fuzz', timeout: 300)
cli_fuzz_args = ['-include', meson.current_source_dir() / 'fuzz/cli_fuzz.h']
cli_solve_fuzz = static_library('cli-solve-fuzz', '../tools/solve.c',
  c_args: cli_fuzz_args + ['-Dmain=jdt_solve_main'], dependencies: libjdt_dep)
cli_trace_fuzz = static_library('cli-trace-fuzz', '../tools/trace.c',
  c_args: cli_fuzz_args + ['-Dmain=jdt_trace_main'], dependencies: libjdt_dep)
fuzz_cli = executable('fuzz-cli-replay', 'fuzz/fuzz-cli.c',
  link_with: [cli_solve_fuzz, cli_trace_fuzz], dependencies: [libjdt_dep])
test('fuzz-cli-replay', fuzz_cli,
  args: [meson.current_source_dir() / 'fuzz/corpus/cli',
         meson.current_source_dir() / 'fuzz/regressions/cli'],
  suite: 'fuzz', timeout: 300)

test('test-tools', find_program('test-tools.sh'),
  args: [jdt_solve_exe, jdt_trace_exe], suite: 'tools', timeout: 300)
