# Shared compile settings for every FullCycle target.

# fullcycle_set_warnings(<target>): warnings on (and errors in CI) for one target.
function(fullcycle_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(FULLCYCLE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# fullcycle_exact_math(<target>): IEEE-faithful arithmetic for the bit-exact simulator.
# No FMA contraction, no fast-math; glibc <cmath> is what highway-env's NumPy calls in libm mode.
# -fno-builtin-pow: GCC otherwise folds pow(x, 2.0) into x * x, which differs from glibc's pow
# (what NumPy calls) in the last bit for some x.
function(fullcycle_exact_math target)
  target_compile_options(${target} PRIVATE -ffp-contract=off -fno-fast-math -fno-builtin-pow)
endfunction()
