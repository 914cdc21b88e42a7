# libFuzzer harness of the exchange readers (clang only, -Dfuzz=true). The exchange sources
# are compiled into the harness with coverage instrumentation; the rest comes from the
# static library.
fuzz_flags = ['-fsanitize=fuzzer']
executable('fuzz_exchange', 'fuzz_exchange.c',
  files('../../src/exchange.c', '../../src/exchange_scan.c', '../../src/exchange_grid.c',
        '../../src/exchange_formats.c', '../../src/exchange_print.c'),
  include_directories : [inc, porient_internal_inc],
  c_args : fuzz_flags,
  link_args : fuzz_flags,
  dependencies : [porient_static_dep, m_dep])
