# One Check executable per area; suites double as meson test suites.
test_env = ['CK_DEFAULT_TIMEOUT=600']
foreach t : [
    ['test-model', 'model'],
    ['test-dp', 'dp'],
    ['test-trace', 'trace'],
  ]
  exe = executable(t[0], t[0] + '.c',
    dependencies: [libjdt_dep, check_dep, m_dep])
  test(t[0], exe, suite: t[1], env: test_env, timeout: 600)
endforeach
