# libFuzzer harnesses (configure with -DNG_FUZZ=ON and CC=clang)
