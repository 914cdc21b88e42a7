# libFuzzer harnesses (clang only, -Dfuzz=true). fuzz_exchange: the exchange readers, their
# sources compiled into the harness with coverage instrumentation, the rest from the static
# library. fuzz_api: the contract of every public function, the whole library compiled
# into it (coverage everywhere), always with ASan + UBSan.
fuzz_flags = ['-fsanitize=fuzzer']
executable('fuzz_exchange', 'fuzz_exchange.c',
  io_sources,
  include_directories : [inc, porient_internal_inc],
  c_args : fuzz_flags,
  link_args : fuzz_flags,
  dependencies : [porient_static_dep, m_dep])

fuzz_api_flags = ['-fsanitize=fuzzer,address,undefined', '-fno-sanitize-recover=undefined']
executable('fuzz_api', 'fuzz_api.c', porient_sources,
  include_directories : [inc, porient_internal_inc],
  c_args : fuzz_api_flags + test_c_args,
  link_args : fuzz_api_flags,
  dependencies : [lapack_deps, m_dep])
