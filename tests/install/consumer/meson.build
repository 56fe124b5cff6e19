# A program outside punchline's tree, built against the installed library through pkg-config
# (tests/install/test_install.py): what another meson project writes.
project('punchline-consumer', 'cpp', default_options : ['cpp_std=c++17', 'warning_level=2'])
executable('consumer', 'consumer.cpp', dependencies : dependency('punchline'))
