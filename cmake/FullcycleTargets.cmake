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

# Link-time optimisation of the simulator (Release): whether the toolchain has it.
include(CheckIPOSupported)
check_ipo_supported(RESULT FULLCYCLE_IPO OUTPUT ipo_message LANGUAGES CXX)
if(NOT FULLCYCLE_IPO)
  message(STATUS "fullcycle: no link-time optimisation (${ipo_message})")
endif()

# fullcycle_link_time_optimised(<target>): -flto=auto on the Release link of an executable.
# fullcycle_env's objects carry GCC's intermediate code, which any link optimises; told -flto on
# that link, GCC gives faster code than when its linker plugin starts the link-time step on its
# own. The apps that step the simulator ask for it; other links (the tests') do not need to.
function(fullcycle_link_time_optimised target)
  if(FULLCYCLE_IPO)
    target_link_options(${target} PRIVATE $<$<CONFIG:Release>:-flto=auto>)
  endif()
endfunction()
