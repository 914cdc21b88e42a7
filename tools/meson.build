porient_tool = executable('porient', 'porient.c',
  dependencies : [porient_dep, m_dep], install : true)

# The benchmark: built, never run by `meson test` (speed is not a unit test).
bench_sources = files('bench/bench.c', 'bench/bench_geometry.c')
executable('porient-bench', bench_sources,
  include_directories : include_directories('bench'),
  dependencies : [porient_dep, m_dep])
