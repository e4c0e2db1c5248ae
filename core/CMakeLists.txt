# The language and its evaluator; knows no renderer.
file(GLOB_RECURSE HFX_CORE_SOURCES CONFIGURE_DEPENDS src/ir/*.cpp src/lang/*.cpp src/compile/*.cpp src/eval/*.cpp
     src/library/*.cpp src/sample/*.cpp src/io/*.cpp)
# The batch evaluator: its lane loops must vectorise and agree with the scalar path bit for
# bit (no FMA contraction; no errno from libm, which nothing reads and which keeps sqrt
# from vectorising). batch_run.h is compiled once per instruction-set level and the
# level is chosen at run time (src/eval/simd_level.cpp).
set(HFX_BATCH_FLAGS -O3 -ffp-contract=off -fno-math-errno)
set_source_files_properties(src/eval/batch.cpp src/eval/batch_portable.cpp PROPERTIES COMPILE_OPTIONS "${HFX_BATCH_FLAGS}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(src/eval/batch_avx2.cpp PROPERTIES COMPILE_OPTIONS "${HFX_BATCH_FLAGS};-march=x86-64-v3")
  set_source_files_properties(src/eval/batch_avx512.cpp PROPERTIES COMPILE_OPTIONS
                              "${HFX_BATCH_FLAGS};-march=x86-64-v4;-mprefer-vector-width=512")
endif()
add_library(hfx_core SHARED ${HFX_CORE_SOURCES})
# The batch JIT (src/eval/batch_jit*.cpp) needs xbyak's header (Debian: libxbyak-dev);
# without it the batch evaluator only interprets.
include(CheckIncludeFileCXX)
check_include_file_cxx(xbyak/xbyak.h HFX_HAVE_XBYAK_HEADER)
if(HFX_HAVE_XBYAK_HEADER)
  file(GLOB HFX_JIT_SOURCES CONFIGURE_DEPENDS src/eval/batch_jit*.cpp)
  set_source_files_properties(${HFX_JIT_SOURCES} PROPERTIES COMPILE_DEFINITIONS HFX_HAVE_XBYAK=1)
else()
  message(WARNING "xbyak/xbyak.h not found (apt-get install libxbyak-dev): the batch evaluator will not compile tapes")
endif()
target_include_directories(hfx_core PUBLIC include PRIVATE src)
find_package(TBB REQUIRED)
target_link_libraries(hfx_core PUBLIC TBB::tbb)
target_compile_options(hfx_core PRIVATE ${HFX_WARNINGS})

# The C API as a shared library (what ctypes hosts such as the Blender add-on load).
